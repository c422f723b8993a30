#!/usr/bin/env python3
"""Writes the hostile input suite (issue 13): the files in tests/data/hostile/ and the table
tests/hostile/cases.tsv that tests/hostile/hostile_test.cpp runs against the real dpslam binary.

    python3 tests/hostile/make_cases.py

Each case is one row: name, kind, expected exit code, a fragment that the program's stderr (or,
for exit 0, its stdout and stderr) must contain (parts separated by " ... " must appear in that
order), and the command line. In command lines {d} is
the data folder tests/data/hostile, {o} a fresh output folder of the case, {t} the repository's
tests/data and {r} the repository. Standard library only; run it again after editing, and
commit the files it writes.
"""

import gzip
import os
import shutil
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(REPO, "tests", "data", "hostile")
TABLE = os.path.join(HERE, "cases.tsv")

rows = []
names = set()


def write(rel, content, mode="w"):
    path = os.path.join(DATA, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    if isinstance(content, str) and "b" not in mode:
        with open(path, "w", newline="\n") as f:
            f.write(content)
    else:
        with open(path, "wb") as f:
            f.write(content)
    return rel


def case(name, kind, code, fragment, command):
    assert name not in names, name
    assert "\t" not in fragment and "\t" not in command
    names.add(name)
    rows.append((name, kind, str(code), fragment, command))


def alias_bomb():
    """YAML whose aliases would expand to 10^9 nodes ("billion laughs")."""
    bomb = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"
    for k in range(1, 9):
        bomb += "%s: &%s [%s]\n" % (chr(97 + k), chr(97 + k), ", ".join(["*" + chr(96 + k)] * 10))
    return bomb


# --- Logs ------------------------------------------------------------------------------------

GOOD_SCAN = "FLASER 3 1.0 2.0 3.0 0 0 0 0 0 0 1.0 h 1.0\n"


def flaser(ranges, pose=(0, 0, 0), odom=(0, 0, 0), t=1.0):
    r = " ".join(str(x) for x in ranges)
    return "FLASER %d %s %s %s %s h %s\n" % (len(ranges), r, " ".join(map(str, pose)),
                                             " ".join(map(str, odom)), t, t)


def log_case(name, text, code, fragment, verb="info", extra=""):
    rel = write("logs/%s.clf" % name, text)
    if verb == "info":
        command = "info {d}/%s -q%s" % (rel, extra)
    else:
        command = "map {d}/%s -o {o} --particles 3%s" % (rel, extra)
    case("log_" + name, "carmen", code, fragment, command)


def located(file, line, field):
    """The start of a located message; the text after it is matched after " ... "."""
    return "%s:%d: %s: ... " % (file, line, field) if field else "%s:%d: ... " % (file, line)


def carmen_logs():
    L = lambda n: "%s.clf" % n
    log_case("empty", "", 1, "empty file: not a log")
    log_case("comments_only", "# just\n# comments\n", 1, "holds no messages, only comments")
    log_case("blank_lines_only", "\n\n   \n\t\n", 1, "empty file")
    log_case("nul_byte", "FLASER 1 1.0 0 0 0 0 0 0 1 h 1\n\x00\n", 1, "binary data (byte 0x00")
    log_case("control_byte", "FLASER 1 1.0 0 0 0 0 0 0 1 h 1\x07\n", 1, "binary data (byte 0x07")
    log_case("keyword_digit", GOOD_SCAN + "9LASER 1 2 3\n", 1,
             located(L("keyword_digit"), 2, "keyword") + "'9LASER' is not a message keyword")
    log_case("keyword_number_first", "1.0 2.0 3.0\n", 1, "not a CARMEN or DP-SLAM log")
    log_case("range_not_number", flaser(["1.0", "abc", "2"]), 1,
             located(L("range_not_number"), 1, "range[1]") + "'abc' is not a number")
    log_case("count_too_small", "FLASER 2 1 2 3 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_too_small"), 1, "num_readings") + "FLASER says 2 readings")
    log_case("count_too_large", "FLASER 9 1 2 3 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_too_large"), 1, "num_readings") + "FLASER says 9 readings")
    log_case("count_negative", "FLASER -3 1 2 3 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_negative"), 1, "num_readings") + "is not a count")
    log_case("count_fraction", "FLASER 2.5 1 2 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_fraction"), 1, "num_readings") + "is not a count")
    log_case("count_huge", "FLASER 999999999999 1 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_huge"), 1, "num_readings") + "allowed range [0, 100000]")
    log_case("count_over_limit", "FLASER 100001 1 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_over_limit"), 1, "num_readings") + "allowed range [0, 100000]")
    log_case("count_exponent", "FLASER 1e3 1 0 0 0 0 0 0 1 h 1\n", 1,
             located(L("count_exponent"), 1, "num_readings") + "is not a count")
    log_case("flaser_no_count", "FLASER\n", 1, located(L("flaser_no_count"), 1, "num_readings"))
    log_case("pose_nan", flaser([1, 2], pose=("nan", 0, 0)), 1,
             located(L("pose_nan"), 1, "x") + "'nan' is not a finite number")
    log_case("pose_inf", flaser([1, 2], odom=(0, "-inf", 0)), 1,
             located(L("pose_inf"), 1, "odom_y") + "is not a finite number")
    log_case("odometry_1e15", flaser([1, 2], odom=("1e15", 0, 0)), 1,
             located(L("odometry_1e15"), 1, "odom_x") + "allowed range [-1e+07, 1e+07] m")
    log_case("odometry_1e308", flaser([1, 2], odom=("1e308", 0, 0)), 1,
             located(L("odometry_1e308"), 1, "odom_x") + "allowed range [-1e+07, 1e+07] m", "map")
    log_case("theta_1e308", flaser([1, 2], odom=(0, 0, "1e308")), 1,
             located(L("theta_1e308"), 1, "odom_theta") + "allowed range [-1e+06, 1e+06] rad")
    log_case("laser_pose_huge", flaser([1, 2], pose=("-2e7", 0, 0)), 1,
             located(L("laser_pose_huge"), 1, "x") + "allowed range")
    log_case("time_negative", flaser([1, 2], t=-1), 1,
             located(L("time_negative"), 1, "ipc_timestamp") + "allowed range [0, 1e+10] s")
    log_case("time_minus_1e308", flaser([1, 2], t="-1e308"), 1,
             located(L("time_minus_1e308"), 1, "ipc_timestamp") + "allowed range [0, 1e+10] s")
    log_case("time_huge", flaser([1, 2], t="3e10"), 1,
             located(L("time_huge"), 1, "ipc_timestamp") + "allowed range [0, 1e+10] s")
    log_case("time_nan", flaser([1, 2], t="nan"), 1,
             located(L("time_nan"), 1, "ipc_timestamp") + "is not a finite number")
    log_case("time_not_number", "ODOM 0 0 0 0 0 0 noon h 1\n", 1,
             located(L("time_not_number"), 1, "ipc_timestamp") + "'noon' is not a number")
    back = flaser([1, 2], t=100) + flaser([1, 2], t=50)
    log_case("time_backwards", back, 1,
             located(L("time_backwards"), 2, "ipc_timestamp") + "time goes backwards by 50 s")
    log_case("time_backwards_names_option", back.replace("h", "host"), 1, "--ignore-timestamps")
    log_case("time_backwards_ignored", back + "ODOM 0 0 0 0 0 0 0 h 0\n", 0,
             "time stamps:     1 stamped 0 (not stamped); 1 go back", extra=" --ignore-timestamps")
    log_case("time_backwards_mapped", back * 2, 0, "dpslam map: 4 scans", "map",
             " --ignore-timestamps --max-scans 4")
    log_case("param_offset_1e308", "PARAM robot_frontlaser_offset 1e308 h 0\n" + GOOD_SCAN, 1,
             located(L("param_offset_1e308"), 1, "robot_frontlaser_offset") +
             "allowed range [-10, 10] m", "map")
    log_case("param_offset_word", "PARAM robot_frontlaser_offset front h 0\n" + GOOD_SCAN, 1,
             located(L("param_offset_word"), 1, "robot_frontlaser_offset") + "is not a number")
    log_case("param_offset_two_words", "PARAM robot_frontlaser_offset 0.1 x 0.2 h 0\n" +
             GOOD_SCAN, 1, located(L("param_offset_two_words"), 1, "robot_frontlaser_offset") +
             "'0.1 x' is not a number")
    log_case("param_max_range_zero", "PARAM robot_front_laser_max 0 h 0\n" + GOOD_SCAN, 1,
             located(L("param_max_range_zero"), 1, "robot_front_laser_max") + "not a positive")
    log_case("param_max_range_negative", "PARAM robot_front_laser_max -3 h 0\n", 1,
             located(L("param_max_range_negative"), 1, "robot_front_laser_max") + "allowed range")
    log_case("param_max_range_1e308", "PARAM robot_front_laser_max 1e308 h 0\n", 1,
             located(L("param_max_range_1e308"), 1, "robot_front_laser_max") +
             "allowed range [0, 1000] m")
    log_case("param_max_range_inf", "PARAM robot_front_laser_max inf h 0\n", 1,
             located(L("param_max_range_inf"), 1, "robot_front_laser_max"))
    log_case("param_resolution_zero", "PARAM laser_front_laser_resolution 0 h 0\n", 1,
             located(L("param_resolution_zero"), 1, "laser_front_laser_resolution"))
    log_case("param_resolution_90", "PARAM laser_front_laser_resolution 90 h 0\n", 1,
             located(L("param_resolution_90"), 1, "laser_front_laser_resolution") +
             "allowed range [0, 45] deg")
    log_case("resolution_span", "PARAM laser_front_laser_resolution 40 h 0\n" +
             flaser([1] * 20), 1,
             located(L("resolution_span"), 2, "num_readings") + "span more than 360 deg")
    log_case("param_short", "PARAM\n", 1, located(L("param_short"), 1, "name") + "line ends early")
    log_case("odom_short", "ODOM 1 2 3\n", 1, located(L("odom_short"), 1, "tv") + "line ends early")
    log_case("odom_long", "ODOM 0 0 0 0 0 0 1 h 1 9\n", 1,
             located(L("odom_long"), 1, "ODOM") + "too many fields")
    log_case("odom_velocity_nan", "ODOM 0 0 0 nan 0 0 1 h 1\n", 1,
             located(L("odom_velocity_nan"), 1, "tv") + "is not a finite number")
    log_case("truepos_short", "TRUEPOS 0 0 0 0 0 0 1 h\n", 1,
             located(L("truepos_short"), 1, "logger_timestamp") + "line ends early")
    log_case("truepos_huge", "TRUEPOS 0 5e7 0 0 0 0 1 h 1\n", 1,
             located(L("truepos_huge"), 1, "true_y") + "allowed range")
    rl = "ROBOTLASER1 0 -1.5708 3.1416 0.0175 %s 0.01 0 2 1.0 2.0 0 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n"
    log_case("robotlaser_short", "ROBOTLASER1 0 -1.5\n", 1,
             located(L("robotlaser_short"), 1, "fov") + "line ends early")
    log_case("robotlaser_max_range_zero", rl % "0", 1,
             located(L("robotlaser_max_range_zero"), 1, "max_range"))
    log_case("robotlaser_max_range_1e9", rl % "1e9", 1,
             located(L("robotlaser_max_range_1e9"), 1, "max_range") + "allowed range")
    log_case("robotlaser_remissions_mismatch", rl.replace(" 2 1.0 2.0 0 ", " 2 1.0 2.0 4 ") % "80",
             1, located(L("robotlaser_remissions_mismatch"), 1, "num_remissions"))
    log_case("robotlaser_fov_1e308",
             rl.replace("3.1416", "1e308") % "80", 1,
             located(L("robotlaser_fov_1e308"), 1, "fov") + "allowed range")
    log_case("robotlaser_type_word", rl.replace("ROBOTLASER1 0 ", "ROBOTLASER1 sick ") % "80", 1,
             located(L("robotlaser_type_word"), 1, "laser_type") + "is not an integer")
    log_case("robotlaser_span", ("ROBOTLASER1 0 -1.5 3.1 1.0 80 0.01 0 9 " + "1 " * 9 +
                                 "0 0 0 0 0 0 0 0 0 0 0 0 1 h 1\n"), 1,
             located(L("robotlaser_span"), 1, "angular_res") + "span more than a full turn")
    # Degenerate but valid.
    log_case("zero_beams", flaser([], t=1) + flaser([], odom=(0.2, 0, 0), t=2), 0, "2 scans",
             "map")
    log_case("all_no_return", flaser([90, "nan", "inf", 0, -1], t=1) +
             flaser([90, 90, 90, 90, 90], odom=(0.2, 0, 0), t=2), 0, "2 scans", "map")
    log_case("one_scan", flaser([1, 2, 3]), 0, "1 scans", "map")
    log_case("no_scans_map", "ODOM 0 0 0 0 0 0 1 h 1\n", 1, "the log has no scans", "map")
    log_case("only_skipped", "NEFF 3\nSYNC 1 2\n", 0, "skipped:         NEFF 1, SYNC 1")
    log_case("odometry_jump_budget", flaser([1, 2, 3]) + flaser([1, 2, 3], odom=(1e6, 0, 0), t=2),
             1, "above the memory budget", "map")
    log_case("mounting_laser_pose", "".join(
        flaser([1, 2], pose=(0.3 + i, 0, 0), odom=(i, 0, 0), t=i + 1) for i in range(3)), 0,
        "laser mounting:  laser_pose (3 scans): x 0.300 m")
    log_case("mounting_corrected_log", "".join(
        flaser([1, 2], pose=(0.3 * i * i, 0, 0), odom=(i, 0, 0), t=i + 1) for i in range(4)), 0,
        "laser mounting:  default_pivot (4 scans)")
    # Gzip.
    big_line = "FLASER 100000 " + "1 " * 2_500_000 + "\n"
    write("logs/long_line.clf.gz", gzip.compress(big_line.encode(), 9, mtime=0), "wb")
    case("log_long_line_gz", "carmen", 1, "line longer than 4 MiB",
         "info {d}/logs/long_line.clf.gz -q")
    write("logs/zeros_bomb.clf.gz", gzip.compress(b"\0" * 50_000_000, 9, mtime=0), "wb")
    case("log_gzip_zeros_bomb", "carmen", 1, "zeros_bomb.clf.gz:1: line longer than 4 MiB",
         "info {d}/logs/zeros_bomb.clf.gz -q")
    write("logs/newline_bomb.clf.gz", gzip.compress(b"\n" * 100_000_000, 9, mtime=0), "wb")
    case("log_gzip_newline_bomb", "carmen", 1, "empty file",
         "info {d}/logs/newline_bomb.clf.gz -q")
    good = gzip.compress(("".join(flaser([1, 2], t=i + 1) for i in range(50))).encode(), 9, mtime=0)
    write("logs/truncated.clf.gz", good[: len(good) // 2], "wb")
    case("log_gzip_truncated", "carmen", 1, "truncated", "info {d}/logs/truncated.clf.gz -q")
    write("logs/gzip_header_only.clf.gz", good[:10], "wb")
    case("log_gzip_header_only", "carmen", 1, "gzip_header_only.clf.gz",
         "info {d}/logs/gzip_header_only.clf.gz -q")
    write("logs/gzip_corrupt.clf.gz", good[:20] + bytes(range(256)) + good[20:], "wb")
    case("log_gzip_corrupt", "carmen", 1, "gzip_corrupt.clf.gz",
         "info {d}/logs/gzip_corrupt.clf.gz -q")
    write("logs/gzip_then_garbage.clf.gz", good + b"\x01\x02garbage", "wb")
    # zlib, like gzip -d, reads the gzip stream and leaves what follows it.
    case("log_gzip_trailing_garbage", "carmen", 0, "scans:           50",
         "info {d}/logs/gzip_then_garbage.clf.gz -q")
    # Files that are not files.
    case("log_directory", "carmen", 1, "logs: is a directory, not a file", "info {d}/logs -q")
    case("log_dev_zero", "carmen", 1, "/dev/zero: is not a regular file (a character device)",
         "info /dev/zero -q")
    case("log_dev_null", "carmen", 1, "/dev/null: is not a regular file", "map /dev/null -o {o}")
    case("log_missing", "carmen", 1, "no_such.clf: no such file", "info {d}/logs/no_such.clf -q")
    os.makedirs(os.path.join(DATA, "links"), exist_ok=True)
    link = os.path.join(DATA, "links", "to_logs_dir.clf")
    if not os.path.lexists(link):
        os.symlink("../logs", link)
    case("log_symlink_to_directory", "carmen", 1, "is a directory, not a file (the link resolves to",
         "info {d}/links/to_logs_dir.clf -q")
    dangling = os.path.join(DATA, "links", "dangling.clf")
    if not os.path.lexists(dangling):
        os.symlink("nowhere.clf", dangling)
    case("log_dangling_symlink", "carmen", 1, "dangling.clf: no such file",
         "info {d}/links/dangling.clf -q")
    case("map_max_memory_tiny", "carmen", 1, "above the memory budget of 1.0 MiB",
         "map {r}/../shared/data/dpslam/loop5.log -o {o} -q --max-scans 3 --max-memory 1M")
    # The filter's own memory grows with the particles: the step's proposals and traces are
    # refused before they are allocated, the map's entries as the pool grows.
    case("map_particles_past_memory", "carmen", 1,
         "scan 2: the step's proposals and traces would need",
         "map {r}/../shared/data/dpslam/loop5.log -o {o} -q --max-scans 3 --particles 100000"
         " --max-memory 256M")
    case("map_entries_past_memory", "carmen", 1, "above the memory budget of 256 MiB",
         "map {r}/../shared/data/dpslam/loop5.log -o {o} -q --max-scans 20 --particles 2000"
         " --max-memory 256M")
    case("map_max_memory_garbage", "usage", 2, "--max-memory",
         "map {t}/eval/crisp.log -o {o} -q --max-memory lots")


def native_logs():
    def native(name, text, code, fragment, verb="info", extra=""):
        rel = write("logs/%s.log" % name, text)
        if verb == "info":
            command = "info {d}/%s -q%s" % (rel, extra)
        else:
            command = "map {d}/%s -o {o} --particles 3%s" % (rel, extra)
        case("native_" + name, "native", code, fragment, command)
    N = lambda n: "%s.log" % n
    native("unknown_keyword", "Odometry 0 0 0\nLaser 2 1 1\nSonar 3 1 2 3\n", 1,
           located(N("unknown_keyword"), 3, "keyword") + "unknown keyword 'Sonar'")
    native("carmen_keyword_later", "Odometry 0 0 0\nFLASER 1 1 0 0 0 0 0 0 1 h 1\n", 1,
           located(N("carmen_keyword_later"), 2, "keyword") + "unknown keyword 'FLASER'")
    native("count_mismatch", "Odometry 0 0 0\nLaser 5 1 2 3\n", 1,
           located(N("count_mismatch"), 2, "num_readings") + "Laser says 5 readings")
    native("count_negative", "Laser -1\n", 1, located(N("count_negative"), 1, "num_readings"))
    native("count_huge", "Laser 4294967297 1\n", 1,
           located(N("count_huge"), 1, "num_readings") + "allowed range [0, 100000]")
    native("odometry_nan", "Odometry nan 0 0\nLaser 1 1\n", 1,
           located(N("odometry_nan"), 1, "x") + "is not a finite number")
    native("odometry_1e308", "Odometry 0 1e308 0\nLaser 1 1\n", 1,
           located(N("odometry_1e308"), 1, "y") + "allowed range", "map")
    native("odometry_short", "Odometry 1 2\n", 1,
           located(N("odometry_short"), 1, "theta") + "line ends early")
    native("odometry_long", "Odometry 1 2 3 4\n", 1,
           located(N("odometry_long"), 1, "Odometry") + "too many fields")
    native("range_word", "Laser 3 1 x 3\n", 1, located(N("range_word"), 1, "range[1]"))
    native("laser_alone", "Laser\n", 1, located(N("laser_alone"), 1, "num_readings"))
    native("only_odometry_map", "Odometry 0 0 0\nOdometry 1 0 0\n", 1, "the log has no scans",
           "map")
    native("zero_beams_map", "Odometry 0 0 0\nLaser 0\nOdometry 0.3 0 0\nLaser 0\n", 0,
           "2 scans", "map")
    native("scan_without_odometry", "Laser 3 1 2 3\n", 0, "scans:           1 (0 with odometry)")
    native("odometry_jump_budget", "Odometry 0 0 0\nLaser 3 1 2 3\nOdometry 0 900000 0\n"
           "Laser 3 1 2 3\n", 1, "above the memory budget", "map")
    native("mounting_native", "Odometry 0 0 0\nLaser 3 1 2 3\n", 0,
           "laser mounting:  native_default (1 scans)")


# --- Trajectories and relations (eval) ---------------------------------------------------------

def tum_line(t, x=0.0, y=0.0, q=(0, 0, 0, 1)):
    return "%s %s %s 0 %s %s %s %s\n" % (t, x, y, *q)


def trajectories():
    truth = "{t}/eval/truth.tum"

    def tum(name, text, code, fragment, role="estimate", extra=""):
        rel = write("trajectories/%s.tum" % name, text)
        if role == "estimate":
            command = "eval -q --estimate {d}/%s --truth %s%s" % (rel, truth, extra)
        else:
            command = "eval -q --estimate %s --truth {d}/%s%s" % (truth, rel, extra)
        case("tum_" + name, "trajectory", code, fragment, command)
    T = lambda n: "%s.tum" % n
    good = "".join(tum_line(100 + 0.2 * k, 0.1 * k) for k in range(20))
    tum("empty", "", 1, "the estimate has 0 poses; scoring needs at least 2 (--partial")
    tum("empty_partial", "", 0, "warning:", extra=" --partial")
    tum("comments_only", "# t x y z qx qy qz qw\n", 1, "the estimate has 0 poses")
    tum("one_pose", tum_line(100), 1, "the estimate has 1 poses; scoring needs at least 2")
    tum("one_pose_partial", tum_line(100), 0, "warning:", extra=" --partial")
    tum("no_overlap", "".join(tum_line(5000 + k) for k in range(5)), 1,
        "no truth pose lies within the estimate's time range")
    tum("no_overlap_partial", "".join(tum_line(5000 + k) for k in range(5)), 0,
        "no truth pose lies within", extra=" --partial")
    tum("index_stamped", "".join(tum_line(k) for k in range(5)), 1,
        "are both stamped alike?")
    tum("truth_empty", "", 1, "the truth has 0 poses", role="truth")
    tum("truth_one_pose", tum_line(100), 1, "the truth has 1 poses", role="truth")
    tum("seven_fields", "100 0 0 0 0 0 1\n", 1,
        located(T("seven_fields"), 1, "qw") + "expected 8 fields, found 7")
    tum("nine_fields", "100 0 0 0 0 0 0 1 5\n", 1, located(T("nine_fields"), 1, "") +
        "expected 8 fields, found 9")
    tum("not_number", good + "x 0 0 0 0 0 0 1\n", 1,
        located(T("not_number"), 21, "t") + "'x' is not a number")
    tum("nan_x", tum_line(100, "nan"), 1, located(T("nan_x"), 1, "x") + "is not a finite number")
    tum("inf_t", tum_line("inf"), 1, located(T("inf_t"), 1, "t") + "is not a finite number")
    tum("time_negative", tum_line(-1), 1,
        located(T("time_negative"), 1, "t") + "allowed range [0, 1e+10]")
    tum("time_minus_1e308", tum_line("-1e308"), 1, located(T("time_minus_1e308"), 1, "t"))
    tum("time_1e308", tum_line("1e308"), 1, located(T("time_1e308"), 1, "t") + "allowed range")
    tum("x_1e308", tum_line(100, "1e308"), 1, located(T("x_1e308"), 1, "x") + "allowed range")
    tum("z_huge", "100 0 0 1e9 0 0 0 1\n", 1, located(T("z_huge"), 1, "z"))
    tum("backwards", tum_line(100) + tum_line(99), 1,
        located(T("backwards"), 2, "t") + "timestamp goes backwards")
    tum("quaternion_zero", tum_line(100, q=(0, 0, 0, 0)), 1,
        located(T("quaternion_zero"), 1, "qw") + "quaternion is not unit")
    tum("quaternion_huge", tum_line(100, q=(0, 0, "1e300", "1e300")), 1,
        located(T("quaternion_huge"), 1, "qw") + "not unit")
    tum("quaternion_tilted", tum_line(100, q=(0.5, 0, 0, 0.866025403784)), 1,
        located(T("quaternion_tilted"), 1, "qx") + "not a planar trajectory")
    tum("binary", b"\x89PNG\r\n\x1a\n\0\0", 1, located(T("binary"), 1, "x") +
        "expected 8 fields, found 1")
    tum("nul_bytes", tum_line(100) + "\0\0\0\n", 1, located(T("nul_bytes"), 2, "") +
        "binary data (byte 0x00")
    case("tum_directory", "trajectory", 1, "trajectories: is a directory",
         "eval -q --estimate {d}/trajectories --truth " + truth)
    case("tum_dev_zero", "trajectory", 1, "/dev/zero: is not a regular file",
         "eval -q --estimate /dev/zero --truth " + truth)
    case("tum_odometry_bad", "trajectory", 1, located(T("nan_x"), 1, "x"),
         "eval -q --estimate {t}/eval/estimate.tum --truth %s --odometry {d}/trajectories/nan_x.tum"
         % truth)


def relations():
    def rel_case(name, text, code, fragment, extra=""):
        rel = write("relations/%s.relations" % name, text)
        case("relations_" + name, "relations", code, fragment,
             "eval -q --estimate {t}/eval/estimate.tum --relations {d}/%s%s" % (rel, extra))
    R = lambda n: "%s.relations" % n
    rel_case("empty", "", 1, "none of its 0 relations lies within the estimate's time range")
    rel_case("no_overlap", "9000 9001 1 0 0 0 0 0\n", 1, "none of its 1 relations lies within")
    rel_case("no_overlap_partial", "9000 9001 1 0 0 0 0 0\n", 0, "relations_count", " --partial --json")
    rel_case("seven_fields", "100 101 1 0 0 0 0\n", 1,
             located(R("seven_fields"), 1, "yaw") + "expected 8 fields, found 7")
    rel_case("not_number", "100 101 one 0 0 0 0 0\n", 1,
             located(R("not_number"), 1, "x") + "'one' is not a number")
    rel_case("roll", "100 101 1 0 0 0.5 0 0\n", 1,
             located(R("roll"), 1, "roll") + "not a planar relation")
    rel_case("pitch", "100 101 1 0 0 0 0.2 0\n", 1, located(R("pitch"), 1, "pitch"))
    rel_case("time_negative", "-5 101 1 0 0 0 0 0\n", 1,
             located(R("time_negative"), 1, "t1") + "allowed range")
    rel_case("time_1e308", "100 1e308 1 0 0 0 0 0\n", 1, located(R("time_1e308"), 1, "t2"))
    rel_case("x_1e308", "100 101 1e308 0 0 0 0 0\n", 1, located(R("x_1e308"), 1, "x"))
    rel_case("yaw_nan", "100 101 1 0 0 0 0 nan\n", 1,
             located(R("yaw_nan"), 1, "yaw") + "is not a finite number")
    rel_case("yaw_huge", "100 101 1 0 0 0 0 1e300\n", 1, located(R("yaw_huge"), 1, "yaw"))


# --- Maps ----------------------------------------------------------------------------------

def pgm(width, height, pixels=None, maxval=255):
    body = bytes(pixels if pixels is not None else [254] * (width * height))
    return b"P5\n%d %d\n%d\n" % (width, height, maxval) + body


MAP_YAML = ("image: %s\nresolution: %s\norigin: [%s, %s, %s]\nnegate: %s\n"
            "occupied_thresh: %s\nfree_thresh: %s\n")


def maps():
    write("maps/good.pgm", pgm(10, 10), "wb")

    def map_case(name, yaml_text, code, fragment, kind="map", as_truth=False):
        rel = write("maps/%s.yaml" % name, yaml_text)
        flag = "--truth-map" if as_truth else "--map"
        other = "--map {t}/eval/map.yaml" if as_truth else "--truth-map {t}/eval/world.yaml"
        case("map_" + name, kind, code, fragment,
             "eval --json --estimate {t}/eval/estimate.tum --truth {t}/eval/truth.tum %s {d}/%s %s"
             % (flag, rel, other))

    def y(image="good.pgm", res="0.1", ox="0", oy="0", oyaw="0", negate="0", occ="0.65",
          free="0.196"):
        return MAP_YAML % (image, res, ox, oy, oyaw, negate, occ, free)
    M = lambda n: "%s.yaml" % n
    map_case("valid", y(), 0, "map_f1")
    map_case("origin_nan", y(ox=".nan"), 1, located(M("origin_nan"), 3, "origin") +
             "is outside the allowed range")
    map_case("origin_nan_truth", y(oy="nan"), 1, located(M("origin_nan_truth"), 3, "origin"),
             as_truth=True)
    map_case("origin_1e308", y(ox="1e308"), 1, located(M("origin_1e308"), 3, "origin"))
    map_case("origin_inf", y(oyaw=".inf"), 1, located(M("origin_inf"), 3, "origin"))
    map_case("origin_two", y().replace("origin: [0, 0, 0]", "origin: [0, 0]"), 1,
             located(M("origin_two"), 3, "origin") + "expected three numbers")
    map_case("origin_word", y(ox="left"), 1, located(M("origin_word"), 3, "origin") +
             "expected a number")
    map_case("resolution_zero", y(res="0"), 1,
             located(M("resolution_zero"), 2, "resolution") + "allowed range (0, 100]")
    map_case("resolution_negative", y(res="-0.05"), 1,
             located(M("resolution_negative"), 2, "resolution"))
    map_case("resolution_nan", y(res=".nan"), 1, located(M("resolution_nan"), 2, "resolution"))
    map_case("resolution_1e308", y(res="1e308"), 1,
             located(M("resolution_1e308"), 2, "resolution"))
    map_case("occupied_above_one", y(occ="1.5"), 1,
             located(M("occupied_above_one"), 5, "occupied_thresh"))
    map_case("free_above_occupied", y(free="0.9"), 1,
             located(M("free_above_occupied"), 6, "free_thresh") + "must be below occupied_thresh")
    map_case("negate_two", y(negate="2"), 1, located(M("negate_two"), 4, "negate"))
    map_case("no_resolution", "image: good.pgm\norigin: [0, 0, 0]\noccupied_thresh: 0.65\n"
             "free_thresh: 0.196\n", 1, "no_resolution.yaml: resolution: required key is missing")
    map_case("image_missing", y(image="nothing.pgm"), 1,
             located(M("image_missing"), 1, "image") + "no such file")
    map_case("image_directory", y(image="."), 1,
             located(M("image_directory"), 1, "image") + "is a directory")
    map_case("image_dev_zero", y(image="/dev/zero"), 1,
             located(M("image_dev_zero"), 1, "image") + "is not a regular file")
    map_case("duplicate_key", y() + "resolution: 0.2\n", 1,
             located(M("duplicate_key"), 7, "resolution") + "key given twice")
    map_case("syntax_error", "image: [good.pgm\nresolution: 0.1\n", 1, "YAML syntax error")
    map_case("a_list", "- image\n- good.pgm\n", 1, "expected a map_server YAML mapping")
    map_case("empty", "", 1, "expected a map_server YAML mapping")
    map_case("complex_key", "? [a, b]\n: 1\n" + y(), 1, "a key must be a plain name")

    def image_case(name, data, code, fragment):
        write("maps/%s.pgm" % name, data, "wb")
        map_case("pgm_" + name, y(image=name + ".pgm"), code, fragment)
    image_case("text", b"hello world\n", 1, "not a PGM: expected P5 or P2")
    image_case("p6", b"P6\n2 2\n255\n" + bytes(12), 1, "expected P5 or P2, found 'P6'")
    image_case("empty", b"", 1, "empty file: not a PGM")
    image_case("truncated", pgm(10, 10)[:40], 1, "pixels: file ends early")
    image_case("width_zero", b"P5\n0 10\n255\n", 1, "width: image has no pixels")
    image_case("maxval_zero", b"P5\n2 2\n0\n" + bytes(4), 1, "maxval 0 is not in 1..255")
    image_case("sixteen_bit", b"P5\n2 2\n65535\n" + bytes(8), 1, "(8-bit PGM)")
    image_case("huge_header", b"P5\n1000000 1000000\n255\n" + bytes(16), 1,
               "exceed the memory budget")
    image_case("side_too_large", b"P5\n9999999 1\n255\n", 1, "is not an integer in 0..1000000")
    image_case("negative_width", b"P5\n-5 5\n255\n", 1, "width:")
    image_case("ascii_above_maxval", b"P2\n2 1\n15\n3 99\n", 1, "'99' is not a pixel value")
    image_case("ascii_word", b"P2\n2 1\n255\n3 x\n", 1, "'x' is not a pixel value")
    image_case("no_space_after_maxval", b"P5\n1 1\n255", 1, "maxval:")


# --- Worlds and scenarios ----------------------------------------------------------------------

WORLDS_REL = "../../../../worlds/"
BASE = ("world: %s\nstart: [1.0, 1.0, 0]\ncommands: [{v: 0.3, w: 0.0, duration_s: 1}]\n")


def scenario_text(world, extra="", base=True, start=True):
    text = BASE % world
    if not start:
        text = text.replace("start: [1.0, 1.0, 0]\n", "")
    if not base:
        text = "world: %s\n" % world
    return text + extra


def worlds():
    def world_case(name, world_text, code, fragment, start="[1.0, 1.0, 0]", mode="w"):
        write("worlds/%s.yaml" % name, world_text, mode)
        scen = write("scenarios/world_%s.yaml" % name,
                     "world: ../worlds/%s.yaml\nstart: %s\n"
                     "commands: [{v: 0.3, w: 0.0, duration_s: 1}]\n" % (name, start))
        case("world_" + name, "world", code, fragment, "simulate {d}/%s -o {o} -q" % scen)
    W = lambda n: "%s.yaml" % n
    room = "walls:\n  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]\n"
    world_case("valid_room", room, 0, "")
    world_case("vertex_1e308", "walls:\n  - polygon: [[0, 0], [1e308, 0], [5, 5]]\n", 1,
               located(W("vertex_1e308"), 2, "walls[0].polygon") + "coordinates must lie within")
    world_case("vertex_1e4", "walls:\n  - polyline: [[0, 0], [10000, 0]]\n", 1,
               located(W("vertex_1e4"), 2, "walls[0].polyline") + "[-2000, 2000] m")
    world_case("vertex_nan", "walls:\n  - polyline: [[0, 0], [.nan, 0]]\n", 1,
               located(W("vertex_nan"), 2, "walls[0].polyline") + "points must be finite")
    world_case("vertex_inf", "walls:\n  - polyline: [[0, 0], [.inf, 0]]\n", 1,
               located(W("vertex_inf"), 2, "walls[0].polyline"))
    world_case("vertex_word", "walls:\n  - polyline: [[0, 0], [east, 0]]\n", 1,
               located(W("vertex_word"), 2, "walls[0].polyline") + "[x, y] numbers")
    world_case("duplicate_points", "walls:\n  - polygon: [[0, 0], [5, 0], [5, 0], [0, 4]]\n", 1,
               located(W("duplicate_points"), 2, "walls[0].polygon") + "points 1 and 2 are closer")
    world_case("closing_edge_zero", "walls:\n  - polygon: [[0, 0], [5, 0], [5, 4], [0, 0.001]]\n",
               1, "points 3 and 0 are closer than 0.005 m")
    world_case("polyline_one_point", "walls:\n  - polyline: [[0, 0]]\n", 1,
               "walls[0].polyline: needs at least 2 points")
    world_case("walls_not_list", "walls: {polygon: [[0, 0], [1, 0], [1, 1]]}\n", 1,
               "walls: must be a list")
    world_case("wall_item_not_map", "walls:\n  - [[0, 0], [1, 0]]\n", 1, "walls[0]: must be a map")
    world_case("unknown_key", room + "roof: true\n", 1, located(W("unknown_key"), 3, "roof") +
               "unknown key")
    world_case("duplicate_key", room + "walls: []\n", 1,
               located(W("duplicate_key"), 3, "walls") + "key given twice")
    world_case("box_size_zero", room + "boxes: [{center: [2, 2], size: [0, 1]}]\n", 1,
               located(W("box_size_zero"), 3, "boxes[0].size") + "allowed range [0.005, 4000] m")
    world_case("box_size_huge", room + "boxes: [{center: [2, 2], size: [1e308, 1]}]\n", 1,
               located(W("box_size_huge"), 3, "boxes[0].size"))
    world_case("box_size_three", room + "boxes: [{center: [2, 2], size: [1, 1, 1]}]\n", 1,
               "boxes[0].size: must be [width, height]")
    world_case("box_angle_1e308", room + "boxes: [{center: [3, 3], size: [0.5, 0.5], "
               "angle_deg: 1e308}]\n", 1, "boxes[0].angle_deg: 1e308 is outside the allowed range")
    world_case("box_center_huge", room + "boxes: [{center: [3e5, 3], size: [0.5, 0.5]}]\n", 1,
               "boxes[0].center: coordinates must lie within")
    world_case("circle_radius_zero", room + "circles: [{center: [3, 3], radius_m: 0}]\n", 1,
               "circles[0].radius_m: 0 is outside the allowed range [0.005, 2000] m")
    world_case("circle_radius_tiny", room + "circles: [{center: [3, 3], radius_m: 1e-9}]\n", 1,
               "circles[0].radius_m: 1e-9 is outside")
    world_case("circle_radius_1e308", room + "circles: [{center: [3, 3], radius_m: 1e308}]\n", 1,
               "circles[0].radius_m: 1e308 is outside")
    world_case("circle_no_radius", room + "circles: [{center: [3, 3]}]\n", 1,
               "circles[0].radius_m: is required")
    world_case("door_tiny", room + "doors: [{from: [2, 2], to: [2, 2.001]}]\n", 1,
               "doors[0].to: a door needs two distinct end points")
    world_case("door_open_word", room + "doors: [{from: [2, 2], to: [2, 3], open: ajar}]\n", 1,
               "doors[0].open: must be true or false, not 'ajar'")
    world_case("empty", "", 1, "(top level): must be a map of keys")
    world_case("only_name", "name: nothing\n", 1, "the world is empty")
    world_case("a_list", "- walls\n", 1, "(top level): must be a map of keys")
    world_case("syntax_error", "walls: [[[0, 0], [1, 0]\n", 1, "YAML syntax error")
    world_case("binary", b"\x00\x01\x02\xff", 1, located(W("binary"), 1, "(top level)") +
               "must be a map of keys", mode="wb")
    world_case("deep_nesting", "walls: " + "[" * 200 + "]" * 200 + "\n", 1,
               "deep_nesting.yaml")
    bomb = alias_bomb()
    world_case("alias_bomb", bomb, 1, "YAML nodes (aliases count each time they are used)")
    world_case("complex_key", "? [walls]\n: 1\n", 1, "a key must be a plain name")
    km = "walls:\n  - polygon: [[0, 0], [1000, 0], [1000, 1000], [0, 1000]]\n"
    world_case("one_km_raster", km, 1, "the ground-truth raster (world.pgm) would be")
    # Image worlds.
    write("worlds/room.pgm", pgm(100, 80, [0 if (r in (0, 79) or c in (0, 99)) else 254
                                           for r in range(80) for c in range(100)]), "wb")
    image = "image: {file: %s, resolution_m: %s, origin: [0, 0]}\n"
    world_case("image_valid", image % ("room.pgm", "0.05"), 0, "")
    world_case("image_missing", image % ("none.pgm", "0.05"), 1,
               "image.file: cannot read image")
    world_case("image_directory", image % (".", "0.05"), 1, "is a directory")
    world_case("image_dev_zero", image % ("/dev/zero", "0.05"), 1,
               "is not a regular file (a character device)")
    write("worlds/not_image.pgm", "just text\n")
    world_case("image_not_image", image % ("not_image.pgm", "0.05"), 1,
               "not a PGM (P5, P2) or PNG")
    world_case("image_resolution_zero", image % ("room.pgm", "0"), 1,
               "image.resolution_m: 0 is outside the allowed range [0.001, 10] m")
    world_case("image_resolution_1e308", image % ("room.pgm", "1e308"), 1,
               "image.resolution_m: 1e308 is outside")
    world_case("image_beyond_2km", "image: {file: room.pgm, resolution_m: 10, origin: [1500, 0]}\n", 1,
               "the world must lie within +-2000 m")
    png_header = b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + struct.pack(
        ">IIBBBBB", 1000000, 1000000, 8, 0, 0, 0, 0)
    write("worlds/huge.png", png_header + struct.pack(">I", zlib.crc32(png_header[12:])), "wb")
    world_case("image_png_huge_header", image % ("huge.png", "0.05"), 1,
               "above the memory budget")
    small = b"\x89PNG\r\n\x1a\n" + struct.pack(">I", 13) + b"IHDR" + struct.pack(
        ">IIBBBBB", 64, 64, 8, 0, 0, 0, 0)
    write("worlds/broken.png", small + b"\0\0\0\0" + b"garbage" * 20, "wb")
    world_case("image_png_damaged", image % ("broken.png", "0.05"), 1, "the PNG data is damaged")
    write("worlds/huge_dims.pgm", b"P5\n200000 200000\n255\n" + bytes(64), "wb")
    world_case("image_pgm_huge_header", image % ("huge_dims.pgm", "0.001"), 1,
               "exceed the memory budget")
    noise = bytes((0 if (r + c) % 2 else 254) for r in range(300) for c in range(300))
    write("worlds/checker.pgm", pgm(300, 300, noise), "wb")
    world_case("image_checkerboard", image % ("checker.pgm", "0.01"), 1,
               "overlaps a wall of the image")
    world_case("image_start_in_wall", image % ("room.pgm", "0.05"), 1,
               "overlaps a wall", start="[0.02, 2.0, 0]")
    world_case("start_outside", room, 1, "lies outside the world", start="[50, 50, 0]")


def scenarios():
    def scen(name, text, code, fragment, verb="simulate"):
        rel = write("scenarios/%s.yaml" % name, text)
        if verb == "simulate":
            command = "simulate {d}/%s -o {o} -q" % rel
        else:
            command = "run {d}/%s -o {o} -q --particles 3" % rel
        case("scenario_" + name, "scenario", code, fragment, command)
    tiny = WORLDS_REL + "tiny_room.yaml"
    S = lambda n: "%s.yaml" % n
    base = scenario_text(tiny)
    scen("valid", base, 0, "")
    scen("physics_step_1e_9", base + "physics_step_s: 1e-9\n", 1,
         located(S("physics_step_1e_9"), 4, "physics_step_s") + "allowed range [1e-04, 0.05] s")
    scen("physics_step_zero", base + "physics_step_s: 0\n", 1, "physics_step_s: 0 is outside")
    scen("physics_step_small_long", base + "physics_step_s: 0.0001\nduration_s: 5000\n", 1,
         "physics steps, more than the 2e+07 allowed")
    scen("duration_1e308", base + "duration_s: 1e308\n", 1,
         located(S("duration_1e308"), 4, "duration_s") + "allowed range [0, 1e+05] s")
    scen("duration_negative", base + "duration_s: -1\n", 1, "duration_s: -1 is outside")
    scen("duration_nan", base + "duration_s: .nan\n", 1, "duration_s: must be a finite number")
    scen("duration_word", base + "duration_s: long\n", 1, "duration_s: must be a number, not 'long'")
    route = "world: %s\nroute: {waypoints: [[1, 1], [3, 1]], laps: %s}\n"
    scen("laps_1e9", route % (tiny, "1000000000"), 1,
         located(S("laps_1e9"), 2, "route.laps") + "1e+09 is outside the allowed range [1, 10000]")
    scen("laps_too_many", route % (tiny, "20000"), 1, "route.laps: 20000 is outside the allowed range [1, 10000]")
    scen("laps_long_route", route % (tiny, "9000"), 1, "more than the 1e+05 s allowed")
    scen("laps_zero", route % (tiny, "0"), 1, "route.laps: 0 is outside")
    scen("laps_fraction", route % (tiny, "1.5"), 1, "route.laps: must be a whole number, not '1.5'")
    scen("route_one_point", "world: %s\nroute: {waypoints: [[1, 1]]}\n" % tiny, 1,
         "route.waypoints: needs at least 2 points")
    scen("route_point_huge", "world: %s\nroute: {waypoints: [[1, 1], [1e308, 1]]}\n" % tiny, 1,
         "route.waypoints: coordinates must lie within")
    scen("route_speed_zero", "world: %s\nroute: {waypoints: [[1, 1], [3, 1]], speed_mps: 0}\n"
         % tiny, 1, "route.speed_mps: 0 is outside the allowed range (0, 1]")
    scen("route_speed_above_robot", "world: %s\nroute: {waypoints: [[1, 1], [3, 1]], "
         "speed_mps: 5}\n" % tiny, 1, "robot.max_speed_mps")
    scen("route_and_commands", base + "route: {waypoints: [[1, 1], [3, 1]]}\n", 1,
         "commands: give either route or commands, not both")
    scen("nothing_to_do", "world: %s\nstart: [1, 1, 0]\n" % tiny, 1, "needs a route, commands")
    scen("start_outside", scenario_text(tiny, start=False) + "start: [100, 100, 0]\n", 1,
         located(S("start_outside"), 3, "start") + "lies outside the world")
    scen("start_in_wall", scenario_text(tiny, start=False) + "start: [0.05, 2, 0]\n", 1,
         "start: the robot (radius 0.30 m) at (0.050000, 2.000000) overlaps a wall")
    scen("start_theta_1e308", scenario_text(tiny, start=False) + "start: [1, 1, 1e308]\n", 1,
         "start: 1e+308 deg is outside the allowed range")
    scen("start_two_numbers", scenario_text(tiny, start=False) + "start: [1, 1]\n", 1,
         "start: must be [x, y, theta_deg]")
    scen("world_dev_zero", BASE % "/dev/zero", 1,
         "world: world file /dev/zero: is not a regular file (a character device)")
    scen("world_directory", BASE % "..", 1, "is a directory, not a file")
    scen("world_missing", BASE % "no_world.yaml", 1, "no_world.yaml: no such file")
    scen("world_is_scenario", BASE % "valid.yaml", 1, "valid.yaml")
    scen("world_empty_string", BASE % "''", 1, "world: is required")
    scen("expect_unknown", base + "expect: {no_such_metric: 1}\n", 1,
         located(S("expect_unknown"), 4, "expect.no_such_metric") + "unknown metric")
    scen("expect_unknown_run", base + "expect: {ate_rmse: 0.1}\n", 1,
         "expect.ate_rmse: unknown metric (eval produces: ate_rmse_m", "run")
    scen("expect_min_suffix", base + "expect: {ate_count_min: 1}\n", 0, "")
    scen("expect_nan", base + "expect: {ate_rmse_m: .nan}\n", 1,
         "expect.ate_rmse_m: must be a finite number")
    scen("expect_word", base + "expect: {ate_rmse_m: small}\n", 1,
         "expect.ate_rmse_m: must be a number, not 'small'")
    scen("slam_not_map", base + "slam: fast\n", 1, "slam: must be a map of SLAM settings")
    scen("slam_bad_range", base + "slam:\n  laser:\n    max_range_m: 1e308\n", 1,
         located(S("slam_bad_range"), 6, "laser.max_range_m") + "allowed range (0, 200]", "run")
    scen("slam_cells_1e6", base + "slam: {laser: {cells_per_m: 1e6}}\n", 1,
         located(S("slam_cells_1e6"), 4, "laser.cells_per_m"), "run")
    scen("slam_particles_1e12", base + "slam:\n  filter: {particles: 1e12}\n", 1,
         located(S("slam_particles_1e12"), 5, "filter.particles") +
         "1000000000000 is outside the allowed range [1, 100000]", "run")
    scen("slam_unknown_key", base + "slam:\n  filter:\n    partcles: 5\n", 1,
         located(S("slam_unknown_key"), 6, "filter.partcles") + "unknown key", "run")
    scen("slam_duplicate_key", base + "slam:\n  filter:\n    particles: 5\n    particles: 6\n", 1,
         located(S("slam_duplicate_key"), 7, "slam.filter.particles") + "key given twice", "run")
    scen("slam_wrong_type", base + "slam: {laser: {sigma_m: [1, 2]}}\n", 1,
         "laser.sigma_m: must be a single value", "run")
    scen("duplicate_top_key", base + "duration_s: 2\nduration_s: 3\n", 1,
         located(S("duplicate_top_key"), 5, "duration_s") + "key given twice in one map (first on line 4)")
    scen("unknown_key", base + "speeed: 3\n", 1, located(S("unknown_key"), 4, "speeed") +
         "unknown key")
    scen("robot_radius_zero", base + "robot: {radius_m: 0, laser_offset_m: 0}\n", 1,
         "robot.radius_m: 0 is outside the allowed range (0, 10] m")
    scen("robot_wheel_base_1e308", base + "robot: {wheel_base_m: 1e308}\n", 1,
         "robot.wheel_base_m: 1e+308 is outside")
    scen("robot_laser_outside", base + "robot: {laser_offset_m: 0.5}\n", 1,
         "robot.laser_offset_m: must be less than robot.radius_m")
    scen("robot_laser_negative", base + "robot: {laser_offset_m: -0.1}\n", 1,
         "robot.laser_offset_m: -0.1 is outside")
    scen("laser_beams_one", base + "laser: {beams: 1}\n", 1,
         "laser.beams: 1 is outside the allowed range [2, 10000]")
    scen("laser_beams_1e9", base + "laser: {beams: 1000000000}\n", 1, "laser.beams: 1e+09 is outside")
    scen("laser_fov_zero", base + "laser: {fov_deg: 0}\n", 1, "laser.fov_deg: 0 is outside")
    scen("laser_fov_1e308", base + "laser: {fov_deg: 1e308}\n", 1, "laser.fov_deg: 1e+308 is outside")
    scen("laser_range_1e308", base + "laser: {max_range_m: 1e308}\n", 1,
         "laser.max_range_m: 1e+308 is outside the allowed range (0, 1000] m")
    scen("laser_rate_huge", base + "laser: {rate_hz: 1e9}\n", 1, "laser.rate_hz: 1e+09 is outside")
    scen("laser_readings_bound", base + "duration_s: 90000\nlaser: {rate_hz: 100, beams: 10000}\n",
         1, "laser readings (time x rate_hz x beams), more than the 2e+08 allowed")
    scen("laser_dropout_two", base + "laser: {dropout_rate: 2}\n", 1,
         "laser.dropout_rate: 2 is outside the allowed range [0, 1]")
    scen("odometry_rate_huge", base + "odometry: {rate_hz: 1e6}\n", 1,
         "odometry.rate_hz: 1e+06 is outside the allowed range (0, 200] Hz")
    scen("odometry_ticks_zero", base + "odometry: {ticks_per_rev: 0}\n", 1,
         "odometry.ticks_per_rev: 0 is outside")
    scen("odometry_ticks_huge", base + "odometry: {ticks_per_rev: 1e12}\n", 1,
         "odometry.ticks_per_rev: 1e12 is outside the allowed range")
    scen("odometry_noise_negative", base + "odometry: {noise: -1}\n", 1,
         "odometry.noise: -1 is outside")
    scen("odometry_error_half", base + "odometry: {wheel_base_error: 0.5}\n", 1,
         "odometry.wheel_base_error: 0.5 is outside the allowed range (-0.5, 0.5)")
    scen("event_time_negative", base + "events: [{kind: bump, time_s: -1}]\n", 1,
         located(S("event_time_negative"), 4, "events[0].time_s") + "-1 is outside")
    scen("event_magnitude_nan", base + "events: [{kind: bump, time_s: 1, magnitude: .nan}]\n", 1,
         "events[0].magnitude: must be a finite number")
    scen("event_bump_1e308", base + "events:\n  - {kind: bump, time_s: 1}\n"
         "  - {kind: bump, time_s: 2, magnitude: 1e308}\n", 1,
         located(S("event_bump_1e308"), 6, "events[1].magnitude") + "1e+308 is outside")
    scen("event_spike_fraction", base + "events: [{kind: encoder_spike, time_s: 1, "
         "magnitude: 0.5}]\n", 1, "events[0].magnitude: must be a whole number of ticks")
    scen("event_slip_forever", base + "events: [{kind: wheel_slip, time_s: 1, "
         "duration_s: 1e9}]\n", 1, "events[0].duration_s: 1e+09 is outside")
    scen("event_kind_unknown", base + "events: [{kind: teleport, time_s: 1}]\n", 1,
         "events[0].kind: unknown event kind 'teleport'")
    scen("event_rate_huge", base + "event_rates: {bump_per_m: 1e9}\n", 1,
         "event_rates.bump_per_m: 1e+09 is outside")
    scen("people_speed_zero", base + "people: [{path: [[1, 1], [2, 2]], speed_mps: 0}]\n", 1,
         "people[0].speed_mps: 0 is outside")
    scen("people_one_point", base + "people: [{path: [[1, 1]]}]\n", 1,
         "people[0].path: needs at least 2 points")
    scen("people_path_huge", base + "people: [{path: [[1, 1], [1e308, 1]]}]\n", 1,
         "people[0].path: coordinates must lie within")
    scen("seed_negative", base + "seed: -1\n", 1, "seed: must be a non-negative integer")
    scen("seed_fraction", base + "seed: 1.5\n", 1, "seed: must be a non-negative integer")
    scen("seed_overflow", base + "seed: 99999999999999999999999\n", 1,
         "seed: must be a non-negative integer")
    scen("command_duration_zero", scenario_text(tiny, base=False) + "start: [1, 1, 0]\n"
         "commands: [{v: 0.3, duration_s: 0}]\n", 1,
         "commands[0].duration_s: 0 is outside the allowed range (0, 1e+05] s")
    scen("command_duration_1e308", scenario_text(tiny, base=False) + "start: [1, 1, 0]\n"
         "commands: [{v: 0.3, duration_s: 1e308}]\n", 1, "commands[0].duration_s: 1e+308")
    scen("command_speed_1e308", scenario_text(tiny, base=False) + "start: [1, 1, 0]\n"
         "commands: [{v: 1e308, duration_s: 1}]\n", 1, "commands[0].v: 1e+308 is outside")
    scen("commands_total_long", scenario_text(tiny, base=False) + "start: [1, 1, 0]\n"
         "commands: [{v: 0, duration_s: 60000}, {v: 0, duration_s: 60000}]\n", 1,
         "more than the 1e+05 s allowed")
    scen("map_resolution_tiny", base + "map_resolution_m: 0.0001\n", 1,
         "map_resolution_m: 1e-04 is outside the allowed range [0.005, 1] m")
    scen("empty", "", 1, "(top level): must be a map of keys")
    scen("top_list", "- world\n", 1, "(top level): must be a map of keys")
    scen("syntax_error", "world: [tiny\n", 1, "YAML syntax error")
    scen("tab_indent", "world: %s\nrobot:\n\tradius_m: 0.3\n" % tiny, 1, "YAML syntax error")
    case("scenario_dev_zero", "scenario", 1, "/dev/zero: is not a regular file",
         "simulate /dev/zero -o {o} -q")
    case("scenario_directory", "scenario", 1, "is a directory", "run {d}/scenarios -o {o} -q")
    case("scenario_max_memory_tiny", "scenario", 1, "above the memory budget of 1.0 MiB",
         "simulate {r}/scenarios/loop_1lap.yaml -o {o} -q --max-memory 1M")


def configs():
    def config(name, text, code, fragment, mode="w"):
        rel = write("configs/%s.yaml" % name, text, mode)
        case("config_" + name, "config", code, fragment,
             "map {t}/eval/crisp.log -o {o} -q --config {d}/%s" % rel)
    C = lambda n: "%s.yaml" % n
    config("empty_file", "", 0, "")
    config("max_range_1e308", "laser:\n  max_range_m: 1e308\n", 1,
           located(C("max_range_1e308"), 2, "laser.max_range_m") + "allowed range (0, 200]")
    config("cells_1e6", "laser:\n  cells_per_m: 1e6\n", 1,
           located(C("cells_1e6"), 2, "laser.cells_per_m") + "allowed range [1, 1000]")
    config("cells_zero", "laser: {cells_per_m: 0}\n", 1, "laser.cells_per_m: 0 is outside")
    config("cells_nan", "laser: {cells_per_m: .nan}\n", 1, "laser.cells_per_m: nan is outside")
    config("sigma_inf", "laser: {sigma_m: .inf}\n", 1, "laser.sigma_m: inf is outside")
    config("particles_1e12", "filter:\n  particles: 1e12\n", 1,
           located(C("particles_1e12"), 2, "filter.particles") +
           "1000000000000 is outside the allowed range [1, 100000]")
    config("particles_zero", "filter: {particles: 0}\n", 1, "filter.particles: 0 is outside")
    config("particles_negative", "filter: {particles: -3}\n", 1,
           "filter.particles: must not be negative")
    config("particles_fraction", "filter: {particles: 2.5}\n", 1,
           "filter.particles: must be a whole number, not '2.5'")
    config("particles_word", "filter: {particles: many}\n", 1,
           "filter.particles: must be a whole number, not 'many'")
    config("samples_below_particles", "filter: {particles: 10, samples: 5}\n", 1,
           "filter.samples: 5 is outside the allowed range [10, 1000000]")
    config("threads_huge", "filter: {threads: 1e9}\n", 1, "filter.threads: 1000000000 is outside")
    config("gate_angle_negative", "filter: {gate_angle_rad: -1}\n", 1,
           "filter.gate_angle_rad: -1 is outside")
    config("recovery_factor_huge", "filter: {recovery_factor: 1e9}\n", 1,
           "filter.recovery_factor: 1000000000 is outside")
    config("beam_stride_zero", "laser: {beam_stride: 0}\n", 1, "laser.beam_stride: 0 is outside")
    config("laser_x_1e308", "laser: {laser_x_m: 1e308}\n", 1,
           "laser.laser_x_m: 1e+308 is outside the allowed range [-10, 10]")
    config("mean_1e308", "motion: {mean_d_d: 1e308}\n", 1, "motion.mean_d_d: 1e+308 is outside")
    config("sigma_negative", "motion: {sigma_c_d: -1}\n", 1, "motion.sigma_c_d: -1 is outside")
    config("outlier_share_two", "motion: {outlier_share: 2}\n", 1,
           "motion.outlier_share: 2 is outside the allowed range [0, 1]")
    config("prior_word", "motion: {prior: duck}\n", 1,
           "motion.prior: must be auto, duke, unbiased or given, not 'duck'")
    config("prior_against_numbers", "motion:\n  prior: duke\n  mean_d_d: 1.0\n", 1,
           located(C("prior_against_numbers"), 2, "motion.prior") + "prior must be given")
    config("learn_every_zero", "motion:\n  learn:\n    every: 0\n", 1,
           located(C("learn_every_zero"), 3, "motion.learn.every") +
           "0 is outside the allowed range [1, 1000000]")
    config("learn_share_two", "motion: {learn: {min_sigma_share: 2}}\n", 1,
           "motion.learn.min_sigma_share: 2 is outside the allowed range (0, 1]")
    config("learn_enabled_maybe", "motion: {learn: {enabled: maybe}}\n", 1,
           "motion.learn.enabled: must be true, false or auto, not 'maybe'")
    config("learn_not_map", "motion: {learn: 3}\n", 1, "motion.learn: expected a map of keys")
    config("bool_maybe", "laser: {mounting_from_log: maybe}\n", 1,
           "laser.mounting_from_log: must be true or false, not 'maybe'")
    config("unknown_section", "lasers: {sigma_m: 1}\n", 1,
           located(C("unknown_section"), 1, "lasers") + "unknown section")
    config("unknown_key", "laser:\n  sigma: 1\n", 1, located(C("unknown_key"), 2, "laser.sigma") +
           "unknown key")
    config("duplicate_key", "filter:\n  particles: 5\n  particles: 6\n", 1,
           located(C("duplicate_key"), 3, "filter.particles") + "key given twice in one map (first on line 2)")
    config("duplicate_section", "laser: {sigma_m: 1}\nlaser: {sigma_m: 2}\n", 1,
           located(C("duplicate_section"), 2, "laser") + "key given twice")
    config("section_not_map", "laser: 3\n", 1, "laser: expected a map of keys")
    config("value_a_list", "laser: {sigma_m: [1, 2]}\n", 1,
           "laser.sigma_m: must be a single value, not a list or map")
    config("top_list", "- laser\n", 1, "expected a map of sections")
    config("syntax_error", "laser: {sigma_m: 1\n", 1, "YAML syntax error")
    config("complex_key", "? [laser]\n: {}\n", 1, "a key must be a plain name")
    config("empty_complex_key", "?\n:\n", 1, "a key must be a plain name")
    config("deep_nesting", "laser: " + "[" * 100 + "]" * 100 + "\n", 1, "nested deeper than 64")
    bomb = alias_bomb()
    config("alias_bomb", bomb, 1, "aliases count each time they are used")
    config("binary", b"\x00\x01\x02", 1, "binary.yaml", mode="wb")
    case("config_dev_zero", "config", 1, "/dev/zero: is not a regular file (a character device)",
         "map {t}/eval/crisp.log -o {o} -q --config /dev/zero")
    case("config_directory", "config", 1, "configs: is a directory",
         "map {t}/eval/crisp.log -o {o} -q --config {d}/configs")
    case("config_missing", "config", 1, "nothing.yaml: no such file",
         "map {t}/eval/crisp.log -o {o} -q --config {d}/configs/nothing.yaml")


def main():
    if os.path.isdir(DATA):
        shutil.rmtree(DATA)
    os.makedirs(DATA)
    carmen_logs()
    native_logs()
    trajectories()
    relations()
    maps()
    worlds()
    scenarios()
    configs()
    with open(TABLE, "w", newline="\n") as f:
        f.write("# Generated by tests/hostile/make_cases.py; do not edit by hand.\n")
        f.write("# name\tkind\texit\tfragment\tcommand\n")
        for row in rows:
            f.write("\t".join(row) + "\n")
    kinds = {}
    for row in rows:
        kinds[row[1]] = kinds.get(row[1], 0) + 1
    print("%d cases: %s" % (len(rows), ", ".join("%s %d" % kv for kv in sorted(kinds.items()))))


if __name__ == "__main__":
    main()
