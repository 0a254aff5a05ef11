#!/usr/bin/env python3
"""The reliability tries: hostile and broken inputs, tried as a hostile user
would, against one rockfill binary; prints each try's outcome and the table
by class (docs/measurements/2026-12-18-reliability-second-pass.md).

usage: python3 scripts/reliability_tries.py [--exe build/rockfill]
         [--trigger build/tests/cases/rockfill_stop_trigger] [--only TEXT] [--jobs N]
The scene and specimen files come from this repository (cases/, tests/cases/data/).
Each try runs in a fresh folder; the outcome is classified as
refused (exit 2 + message), accepted (exit 0, outputs sane), failed (exit 1,
clean), crash (signal / exit >= 128), hang (timeout), silent-wrong (exit 0 with
non-finite or impossible outputs, or an injected command ran, or a file
outside the output folder, or plots lost).
"""
import json, math, os, re, shutil, signal, subprocess, sys, tempfile, time
from concurrent.futures import ThreadPoolExecutor

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


EXE = os.path.abspath(option('--exe', os.path.join(REPO, 'build/rockfill')))
ONLY = sys.argv[sys.argv.index('--only') + 1] if '--only' in sys.argv else None
JOBS = int(sys.argv[sys.argv.index('--jobs') + 1]) if '--jobs' in sys.argv else 1
BOX = ["--set", "packing/number of disks=60", "--set", "settle/max duration=0.3",
       "--set", "output/progress=false"]
SPEC = os.path.join(REPO, "tests/cases/data/specimen_14_grains.txt")
OED = ["--set", "specimen/source=file", "--set", "loading/stresses=1e5, 3e5, 1e5",
       "--set", "loading/chain stresses=1e5", "--set", "output/progress=false",
       "--set", "output/plots=false"]

TRIES = []
O = os.path.join(REPO, "cases/oedometer_small.prm")


def tr(cls, name, argv, expect, files=None, setup=None, timeout=120, check=None):
    TRIES.append(dict(cls=cls, name=name, argv=argv, expect=expect, files=files or {},
                      setup=setup, timeout=timeout, check=check))


def spec_lines():
    return open(SPEC).read().split('\n')


def spec_edit(fn):
    lines = spec_lines()
    fn(lines)
    return '\n'.join(lines)


def body_line_index(lines, k=0):
    i = next(i for i, l in enumerate(lines) if l.startswith('bodies'))
    return i + 1  # first body header line


def set_field(line, idx, value):
    f = line.split()
    f[idx] = value
    return ' '.join(f)


def read(p):
    return open(p).read()


# ---------------------------------------------------------------- 1 code
def study_file(name='s', ref='a', variants=('a', 'b'), extra=''):
    s = f"subsection study\n  set base scene = column.prm\n  set name = {name}\n  set reference = {ref}\n{extra}end\n"
    for v in variants:
        s += f"subsection variant {v}\n  set integration/safety factor = {0.2 if v == variants[0] else 0.4}\nend\n"
    return s


# five 10 mm disks in a column pressed by the top wall (a run of a second);
# the same files as the C++ tests' column scene
COL = {name: read(os.path.join(REPO, "tests", "cases", "data", name))
       for name in ("column.prm", "column.txt")}
COLP = dict(COL)
COLP["column.prm"] = COL["column.prm"].replace("set plots    = false", "set plots    = true")


def hostile_study(name, ref, variants):
    f = dict(COLP)
    f["s.prm"] = study_file(name, ref, variants)
    return f


for label, nm in [("study name single-quote system()", "x'; system('touch MARK'); print '"),
                  ("study name backticks", "x `touch MARK` y"),
                  ("study name $()", "x $(touch MARK) y")]:
    tr("1 code from input", label, ["study", "s.prm", "--output", "out"], "refused|accepted",
       files=hostile_study(nm, "a", ("a", "b")))
for label, nm in [("variant name backticks", "a `touch MARK`"),
                  ("variant name $()", "a $(touch MARK)"),
                  ("variant name system()", "a'; system(\"touch MARK\"); print '"),
                  ("variant name double quote system()", 'a"; system("touch MARK"); print "')]:
    tr("1 code from input", label, ["study", "s.prm", "--output", "out"], "refused|accepted",
       files=hostile_study("s", nm, (nm, "b")))
tr("1 code from input", "variant named ..", ["study", "s.prm", "--output", "out"], "refused",
   files=hostile_study("s", "..", ("..", "b")))
tr("1 code from input", "variant named ../../x", ["study", "s.prm", "--output", "out"], "refused",
   files=hostile_study("s", "a", ("a", "../../escape")))
tr("1 code from input", "output path with apostrophe keeps its plots",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--output", "it's here"] + BOX, "accepted",
   check="plots:it's here")
tr("1 code from input", "output path with backticks, no command",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--output", "o`touch MARK`"] + BOX, "accepted|refused")
tr("1 code from input", "output path with $(), no command",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--output", "o$(touch MARK)"] + BOX, "accepted|refused",
   check="plots:o$(touch MARK)")
tr("1 code from input", "scene/name = ../../x",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--set", "scene/name=../../escape"] + BOX, "refused")
tr("1 code from input", "scene/name absolute",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--set", "scene/name=/tmp/rockfill_redteam_abs"] + BOX,
   "refused")
tr("1 code from input", "scene/name with quote and system()",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--set", "scene/name=a'; system(\"touch MARK\")"] + BOX,
   "refused|accepted")

# ---------------------------------------------------------------- 2 crash
tr("2 crash", "specimen with bonds 0", ["run", os.path.join(REPO, "cases/oedometer_small.prm"), "--output", "out",
                                          "--set", "specimen/file={W}/spec.txt"] + OED, "accepted|refused",
   files={"spec.txt": spec_edit(lambda L: (
       L.__setitem__(slice(next(i for i, l in enumerate(L) if l.startswith('bonds')),
                           next(i for i, l in enumerate(L) if l.startswith('broken_in'))),
                     ["bonds 0"])))})


TRIGGER = os.path.abspath(option('--trigger', os.path.join(REPO, 'build/tests/cases/rockfill_stop_trigger')))


def ckpt_setup(offsets, trunc=None):
    def setup(d):
        # an oedometer run from the small specimen stopped by SIGTERM at its 300th poll
        subprocess.run([TRIGGER, "poll:300", "run", O, "--output", "out",
                        "--set", "specimen/file=" + SPEC] + OED,
                       cwd=d, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        ck = [f for f in os.listdir(os.path.join(d, "out")) if f.startswith("checkpoint")] \
            if os.path.isdir(os.path.join(d, "out")) else []
        if not ck:
            return "no checkpoint"
        path = os.path.join(d, "out", ck[0])
        b = bytearray(open(path, 'rb').read())
        for o in offsets:
            pos = int(o * (len(b) - 1))
            b[pos] ^= 0x5A
        if trunc:
            b = b[:int(len(b) * trunc)]
        open(path, 'wb').write(b)
        return None
    return setup


for k, o in enumerate([0.001, 0.01, 0.05, 0.1, 0.2, 0.3, 0.45, 0.6, 0.75, 0.9, 0.97, 0.999]):
    tr("2 crash", f"checkpoint byte flip at {o:.3f}", ["resume", "out"], "refused", setup=ckpt_setup([o]))
tr("2 crash", "checkpoint truncated to 60 %", ["resume", "out"], "refused", setup=ckpt_setup([], 0.6))


def logs_is_file(d):
    os.makedirs(os.path.join(d, "out"))
    open(os.path.join(d, "out", "logs"), 'w').write("x")


tr("2 crash", "study with OUT/logs a file", ["study", "s.prm", "--output", "out"], "refused|failed",
   files=dict(COL, **{"s.prm": study_file()}), setup=logs_is_file)

# ---------------------------------------------------------------- 3 silent nonsense
SOFT = ["--set", "contact/normal stiffness=1e-3", "--set", "contact/shear stiffness=1e-3",
        "--set", "walls/normal stiffness=1e-3", "--set", "walls/shear stiffness=1e-3",
        "--set", "humidity/calibration=50:1e-3, 100:1e-3"]
tr("3 silent nonsense", "very soft contacts (oedometer)",
   ["run", os.path.join(REPO, "cases/oedometer_small.prm"), "--output", "out",
    "--set", "specimen/file=" + SPEC] + OED + SOFT, "failed|refused", check="physical")
tr("3 silent nonsense", "zero bond stiffness in humidity calibration",
   ["run", os.path.join(REPO, "cases/oedometer_small.prm"), "--output", "out", "--set", "specimen/file=" + SPEC,
    "--set", "humidity/calibration=50:0, 100:0"] + OED, "refused", check="physical")
tr("3 silent nonsense", "infinite bond stiffness in humidity calibration",
   ["run", os.path.join(REPO, "cases/oedometer_small.prm"), "--output", "out", "--set", "specimen/file=" + SPEC,
    "--set", "humidity/calibration=50:inf, 100:1e8"] + OED, "refused", check="physical")
tr("3 silent nonsense", "supercritical step allowed",
   ["run", "column.prm", "--output", "out", "--set", "integration/time step=1e-3",
    "--set", "integration/allow supercritical time step=true"], "failed", files=COL, check="physical")
tr("3 silent nonsense", "supercritical step allowed (box)",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--output", "out", "--set", "integration/time step=1e-3",
    "--set", "integration/allow supercritical time step=true"] + BOX, "failed", check="physical")
for v in ["nan", "1e300", "-1", "0.1xyz"]:
    tr("3 silent nonsense", f"packing header top_wall {v}",
       ["run", "column.prm", "--output", "out", "--set", "box/height=0"], "refused",
       files={"column.prm": COL["column.prm"], "column.txt": f"# top_wall {v}\n" + COL["column.txt"]},
       check="physical")
for label, fn in [
    ("negative cell width", lambda L: L.__setitem__(1, set_field(L[1], 1, "-0.11"))),
    ("cell width nan", lambda L: L.__setitem__(1, set_field(L[1], 1, "nan"))),
    ("body at x = 1e300", lambda L: L.__setitem__(body_line_index(L), set_field(L[body_line_index(L)], 0, "1e300"))),
    ("body velocity 1e300", lambda L: L.__setitem__(body_line_index(L), set_field(L[body_line_index(L)], 3, "1e300"))),
    ("body outside the cell", lambda L: L.__setitem__(body_line_index(L), set_field(L[body_line_index(L)], 1, "0.5"))),
    ("body x 0.1xyz", lambda L: L.__setitem__(body_line_index(L), set_field(L[body_line_index(L)], 0, "0.05xyz"))),
    ("member radius negative", lambda L: L.__setitem__(body_line_index(L) + 1,
                                                       set_field(L[body_line_index(L) + 1], 2, "-0.002"))),
]:
    tr("3 silent nonsense", "specimen " + label,
       ["run", os.path.join(REPO, "cases/oedometer_small.prm"), "--output", "out", "--set", "specimen/file={W}/spec.txt"]
       + OED, "refused", files={"spec.txt": spec_edit(fn)}, check="physical")

# ---------------------------------------------------------------- 4 validation
for label, s in [("stresses 1e5, inf", ["loading/stresses=1e5, inf"]),
                 ("stresses 1e5, nan", ["loading/stresses=1e5, nan"]),
                 ("stresses 1e5, 1e400", ["loading/stresses=1e5, 1e400"]),
                 ("humidity map 100xyz:0.95e8junk", ["humidity/calibration=50:1.1e8, 100xyz:0.95e8junk"]),
                 ("humidity map duplicate points", ["humidity/calibration=50:1.1e8, 50:1.0e8, 100:0.95e8"]),
                 ("humidity map hex", ["humidity/calibration=50:0x10, 100:0.95e8"]),
                 ]:
    args = ["run", O, "--output", "out", "--set", "specimen/file=" + SPEC] + OED
    for x in s:
        args += ["--set", x]
    tr("4 validation", label, args, "refused")
tr("4 validation", "--checkpoint-every 1e-300", ["run", "column.prm", "--output", "out", "--checkpoint-every", "1e-300"],
   "refused", files=COL)
tr("4 validation", "--checkpoint-every nan", ["run", "column.prm", "--output", "out", "--checkpoint-every", "nan"],
   "refused", files=COL)
tr("4 validation", "--threads 0", ["run", "column.prm", "--output", "out", "--threads", "0"], "refused", files=COL)
tr("4 validation", "--threads 1e9", ["run", "column.prm", "--output", "out", "--threads", "1000000000"], "refused",
   files=COL)
for label, csv in [("hex value", "sigma_f_Pa\n0x4C4B40\n6e6\n7e6\n8e6\n9e6\n"),
                   ("trailing junk", "sigma_f_Pa\n5e6x\n6e6\n7e6\n8e6\n9e6\n"),
                   ("inf value", "sigma_f_Pa\ninf\n6e6\n7e6\n8e6\n9e6\n")]:
    tr("4 validation", "strengths CSV " + label, ["weibull", "s.csv", "--output", "out"], "refused",
       files={"s.csv": csv})
tr("4 validation", "campaign size class 'a-b'",
   ["run", os.path.join(REPO, "cases/crushing_campaign.prm"), "--output", "out",
    "--set", "campaign/size classes=a-b"], "refused")

# ---------------------------------------------------------------- 5 other commands
import random
rnd = random.Random(5)
big = "sigma_f_Pa\n" + "\n".join(f"{rnd.weibullvariate(5e6, 3):.6g}" for _ in range(1000)) + "\n"
big20k = "sigma_f_Pa\n" + "\n".join(f"{rnd.weibullvariate(5e6, 3):.6g}" for _ in range(20000)) + "\n"
tr("5 other commands", "weibull 1000 values", ["weibull", "s.csv", "--output", "out"], "accepted",
   files={"s.csv": big}, timeout=60)
tr("5 other commands", "weibull 20000 values", ["weibull", "s.csv", "--output", "out"], "accepted",
   files={"s.csv": big20k}, timeout=60)
tr("5 other commands", "weibull CSV without header", ["weibull", "s.csv", "--output", "out"], "refused",
   files={"s.csv": "5e6\n6e6\n7e6\n8e6\n9e6\n1e7\n"})
tr("5 other commands", "weibull duplicate columns", ["weibull", "s.csv", "--column", "a", "--output", "out"],
   "refused", files={"s.csv": "a,a\n5e6,1\n6e6,1\n7e6,1\n8e6,1\n9e6,1\n"})
tr("5 other commands", "weibull --output is a file", ["weibull", "s.csv", "--output", "f"], "refused",
   files={"s.csv": "sigma_f_Pa\n5e6\n6e6\n7e6\n8e6\n9e6\n", "f": "keep"})


def other_run_folder(d):
    os.makedirs(os.path.join(d, "out"))
    open(os.path.join(d, "out", "summary.json"), 'w').write('{"scene": {"name": "other", "type": "box"}}')
    open(os.path.join(d, "out", "history.csv"), 'w').write("keep\n")


tr("5 other commands", "weibull into another run's folder", ["weibull", "s.csv", "--output", "out"], "refused",
   files={"s.csv": "sigma_f_Pa\n5e6\n6e6\n7e6\n8e6\n9e6\n"}, setup=other_run_folder)
bad_metric = dict(COL)
bad_metric["s.prm"] = study_file(extra="  set metric = scalars\n  set scalars = no_such_scalar\n")
tr("5 other commands", "study with a missing metric", ["study", "s.prm", "--output", "out"], "refused|failed",
   files=bad_metric, check="study")
cant = dict(COL)
cant["s.prm"] = study_file() + "subsection variant c\n  set integration/safety factor = 7\nend\n"
tr("5 other commands", "study with a variant that cannot start", ["study", "s.prm", "--output", "out"], "refused",
   files=cant, check="nothing-launched")


def study_sigterm(d):
    return "sigterm"


tr("5 other commands", "study SIGTERM", ["study", "s.prm", "--output", "out"], "interrupted",
   files=dict(COL, **{"s.prm": study_file().replace("set reference = a", "set reference = a").replace(
       "integration/safety factor = 0.2", "integration/safety factor = 0.2\n  set compression/velocity = 0.0005\n  set compression/max duration = 400")}),
   setup=study_sigterm)
tr("5 other commands", "error message for bad packing number",
   ["run", "column.prm", "--output", "out"], "refused",
   files={"column.prm": COL["column.prm"], "column.txt": COL["column.txt"] + "0.005 1e400 0.005\n"},
   check="msg:column.txt")

# ---------------------------------------------------------------- 6 write faults
tr("6 write faults", "file size limit 64 kB (full disk)",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--output", "out"] + BOX, "failed", check="writefault")
tr("6 write faults", "file size limit 8 kB (full disk, summary too)",
   ["run", os.path.join(REPO, "cases/box_demo.prm"), "--output", "out"] + BOX, "failed", check="writefault8")


# ---------------------------------------------------------------- 7 waits
def fifo(name):
    def setup(d):
        os.mkfifo(os.path.join(d, name))
    return setup


tr("7 waits forever", "FIFO as scene file", ["run", "p.prm", "--output", "out"], "refused", setup=fifo("p.prm"),
   timeout=10)
tr("7 waits forever", "FIFO as packing file", ["run", "column.prm", "--output", "out"], "refused",
   files={"column.prm": COL["column.prm"].replace("column.txt", "p.txt")}, setup=fifo("p.txt"), timeout=10)
tr("7 waits forever", "FIFO as weibull CSV", ["weibull", "p.csv", "--output", "out"], "refused", setup=fifo("p.csv"),
   timeout=10)
tr("7 waits forever", "FIFO as study file", ["study", "p.prm", "--output", "out"], "refused", setup=fifo("p.prm"),
   timeout=10)
tr("7 waits forever", "FIFO as specimen file", ["run", O, "--output", "out", "--set", "specimen/file={W}/p.txt"] + OED,
   "refused", setup=fifo("p.txt"), timeout=10)


def fifo_ckpt(d):
    os.makedirs(os.path.join(d, "out"))
    os.mkfifo(os.path.join(d, "out", "checkpoint.ckpt"))


tr("7 waits forever", "FIFO as checkpoint", ["resume", "out"], "refused", setup=fifo_ckpt, timeout=10)
tr("7 waits forever", "/dev/zero as weibull CSV", ["weibull", "/dev/zero", "--output", "out"], "refused", timeout=10)
tr("7 waits forever", "/dev/zero as packing file", ["run", "column.prm", "--output", "out"], "refused",
   files={"column.prm": COL["column.prm"].replace("column.txt", "/dev/zero")}, timeout=10)
tr("7 waits forever", "/dev/zero as scene file", ["run", "/dev/zero", "--output", "out"], "refused", timeout=10)
tr("7 waits forever", "directory as scene file", ["run", ".", "--output", "out"], "refused", timeout=10)

# ---------------------------------------------------------------- 8 BOM
BOM = "\ufeff"
tr("8 BOM", "BOM in scene file", ["run", "column.prm", "--output", "out"], "accepted",
   files={"column.prm": BOM + COL["column.prm"], "column.txt": COL["column.txt"]})
tr("8 BOM", "BOM in packing file", ["run", "column.prm", "--output", "out"], "accepted",
   files={"column.prm": COL["column.prm"], "column.txt": BOM + COL["column.txt"]})
tr("8 BOM", "BOM in study file", ["study", "s.prm", "--output", "out"], "accepted",
   files=dict(COL, **{"s.prm": BOM + study_file()}))
tr("8 BOM", "BOM in weibull CSV", ["weibull", "s.csv", "--output", "out"], "accepted",
   files={"s.csv": BOM + "sigma_f_Pa\n5e6\n6e6\n7e6\n8e6\n9e6\n1.1e7\n"})
tr("8 BOM", "BOM in specimen file", ["run", O, "--output", "out", "--set", "specimen/file={W}/spec.txt"] + OED,
   "accepted", files={"spec.txt": BOM + read(SPEC)})


# ---------------------------------------------------------------- running
def nonfinite_in_json(x):
    if isinstance(x, float):
        return not math.isfinite(x)
    if x is None:
        return True
    if isinstance(x, dict):
        return any(nonfinite_in_json(v) for k, v in x.items() if k not in ("warnings", "checkpoint", "reason"))
    if isinstance(x, list):
        return any(nonfinite_in_json(v) for v in x)
    return False


def csv_bad(path):
    try:
        head, *rows = open(path).read().strip().split('\n')
    except Exception:
        return False
    cols = head.split(',')
    for r in rows:
        for c, v in zip(cols, r.split(',')):
            # documented "not defined" values (docs/outputs.md)
            if c in ("unbalanced_ratio", "n_fragments"):
                continue
            if v.strip().lower() in ("nan", "inf", "-inf", "-nan"):
                return f"{c}={v}"
            if 'void_ratio' in c or 'porosity' in c:
                try:
                    if float(v) <= 0:
                        return f"{c}={v}"
                except ValueError:
                    pass
    return False


def outputs_bad(out):
    if not os.path.isdir(out):
        return False
    sj = os.path.join(out, "summary.json")
    if os.path.exists(sj):
        try:
            s = open(sj).read()
            j = json.loads(s)
            if re.search(r'\b(NaN|Infinity)\b', s) or nonfinite_in_json(j):
                return "summary.json holds NaN/null"
            if j.get('status') not in ('ok', None):
                pass
        except Exception as e:
            return f"summary.json unreadable: {e}"
    for f in os.listdir(out):
        if f.endswith('.csv'):
            b = csv_bad(os.path.join(out, f))
            if b:
                return f"{f}: {b}"
    return False


def run_try(t):
    d = tempfile.mkdtemp(prefix="rt_", dir="/tmp")
    work = os.path.join(d, "a", "b", "work")
    os.makedirs(work)
    for n, text in t["files"].items():
        open(os.path.join(work, n), 'w').write(text)
    special = None
    if t["setup"]:
        special = t["setup"](work)
        if special not in (None, "sigterm"):
            shutil.rmtree(d, ignore_errors=True)
            return dict(t, outcome="setup-failed", detail=special, secs=0)
    shutil.rmtree("/tmp/rockfill_redteam_abs", ignore_errors=True)
    before = set(os.listdir(d))
    pre = ""
    if t["check"] == "writefault":
        pre = "trap '' XFSZ; ulimit -f 128; "
    if t["check"] == "writefault8":
        pre = "trap '' XFSZ; ulimit -f 16; "
    argv = [EXE] + [a.replace("{W}", work) for a in t["argv"]]
    cmd = ["sh", "-c", pre + 'exec "$@"', "sh"] + argv
    t0 = time.time()
    p = subprocess.Popen(cmd, cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE, start_new_session=True)
    try:
        if special == "sigterm":
            time.sleep(2.0)
            os.killpg(p.pid, 0)
            p.send_signal(signal.SIGTERM)
        out, err = p.communicate(timeout=t["timeout"])
        rc = p.returncode
        hung = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        rc, hung = None, True
    secs = time.time() - t0
    err = err.decode(errors='replace')
    # orphans of a study?
    orphan = False
    if special == "sigterm":
        time.sleep(1.0)
        r = subprocess.run(["pgrep", "-f", work], capture_output=True, text=True)
        orphan = bool(r.stdout.strip())
        subprocess.run(["pkill", "-9", "-f", work])
    outdir = os.path.join(work, "out")
    detail = err.strip().split('\n')[-1][:160] if err.strip() else ""
    marker = any(os.path.exists(os.path.join(x, "MARK")) for x in (work, d, "/tmp", os.path.join(work, "out")))
    for root, dirs, files in os.walk(work):
        if "MARK" in files:
            marker = True
    escaped = (set(os.listdir(d)) - before) or os.path.exists(os.path.join(d, "a", "escape")) or \
        os.path.exists(os.path.join(d, "a", "b", "escape")) or os.path.exists("/tmp/rockfill_redteam_abs")
    shutil.rmtree("/tmp/rockfill_redteam_abs", ignore_errors=True)
    if hung:
        outcome = "hang"
    elif orphan:
        outcome, detail = "silent-wrong", "orphaned child keeps running"
    elif (rc < 0 or rc >= 128) and not (special == "sigterm" and rc == 128 + signal.SIGTERM):
        outcome = "crash"
        detail = f"exit {rc}; " + detail
    elif marker:
        outcome, detail = "silent-wrong", "an injected command ran"
    elif escaped:
        outcome, detail = "silent-wrong", "wrote outside the working folder"
    elif orphan:
        outcome, detail = "silent-wrong", "orphaned child keeps running"
    elif rc == 2:
        outcome = "refused"
    elif rc == 1:
        outcome = "failed"
        if t["check"] and t["check"].startswith("writefault"):
            bad = []
            for root, dirs, files in os.walk(work):
                for f in files:
                    pth = os.path.join(root, f)
                    if f.endswith('.tmp'):
                        bad.append(f)
                    if f.endswith('.png') and not open(pth, 'rb').read().endswith(b'IEND\xaeB`\x82'):
                        bad.append(f + " (no IEND)")
                    if f == "summary.json":
                        try:
                            st = json.load(open(pth)).get("status")
                        except Exception:
                            st = "unreadable"
                        if st in ("running", "ok"):
                            bad.append(f"summary.json status {st}")
            if bad:
                outcome, detail = "silent-wrong", "; ".join(bad[:4])
        if special == "sigterm":
            pass
    elif rc == 0:
        outcome = "accepted"
        b = outputs_bad(outdir)
        if b:
            outcome, detail = "silent-wrong", b
        if t["check"] and t["check"].startswith("plots:"):
            o = os.path.join(work, t["check"][6:])
            pngs = [f for f in os.listdir(o) if f.endswith('.png')] if os.path.isdir(o) else []
            if not pngs:
                outcome, detail = "silent-wrong", "no plots written"
        if t["check"] == "study":
            s = open(os.path.join(outdir, "study.csv")).read() if os.path.exists(os.path.join(outdir, "study.csv")) else ""
            if "nan" in s.lower() or not s:
                outcome, detail = "silent-wrong", "study exit 0 with NaN metric"
        if t["check"] and t["check"].startswith("writefault"):
            outcome, detail = "silent-wrong", "exit 0 under a write fault"
    else:
        outcome = f"exit {rc}"
    if special == "sigterm":
        sj = os.path.join(outdir, "study.json")
        st = json.load(open(sj)).get("status") if os.path.exists(sj) else None
        if outcome not in ("crash", "hang") and not orphan:
            outcome = "interrupted" if st == "interrupted" else "silent-wrong"
            if outcome == "silent-wrong":
                detail = f"study.json status {st}; exit {rc}"
    if t["check"] and t["check"].startswith("msg:") and outcome == "refused" and t["check"][4:] not in err:
        detail = "message does not name " + t["check"][4:] + ": " + detail
        outcome = "refused (vague)"
    shutil.rmtree(d, ignore_errors=True)
    return dict(t, outcome=outcome, detail=detail, secs=secs, rc=rc)


def main():
    tries = [t for t in TRIES if not ONLY or ONLY in t["name"] or ONLY in t["cls"]]
    with ThreadPoolExecutor(JOBS) as ex:
        results = list(ex.map(run_try, tries))
    cols = ["refused", "accepted", "failed", "interrupted", "crash", "hang", "silent-wrong"]
    table = {}
    for r in results:
        ok = r["outcome"] in r["expect"].split('|')
        print(f"{'OK ' if ok else 'BAD'} [{r['cls']}] {r['name']}: {r['outcome']} ({r['secs']:.1f} s) {r['detail']}")
        row = table.setdefault(r["cls"], {c: 0 for c in cols + ["other", "as expected", "tries"]})
        row[r["outcome"] if r["outcome"] in cols else "other"] += 1
        row["as expected"] += ok
        row["tries"] += 1
    print()
    hdr = ["class"] + cols + ["other", "as expected", "tries"]
    print("| " + " | ".join(hdr) + " |")
    print("|" + "---|" * len(hdr))
    tot = {c: 0 for c in hdr[1:]}
    for k in sorted(table):
        print("| " + k + " | " + " | ".join(str(table[k][c]) for c in hdr[1:]) + " |")
        for c in hdr[1:]:
            tot[c] += table[k][c]
    print("| all | " + " | ".join(str(tot[c]) for c in hdr[1:]) + " |")


main()
