laser: {mounting_from_log: maybe}
