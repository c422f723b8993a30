? [laser]
: {}
