? [walls]
: 1
