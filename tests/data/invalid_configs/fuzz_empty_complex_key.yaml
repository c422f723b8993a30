# expect: a key must be a plain name, not a list, a map or empty
# line: 5
# found by fuzz_slam_config: an empty complex key (yaml-cpp threw bad conversion)
?
:
