# expect: the world is empty
name: nothing_here
