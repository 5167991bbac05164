"""Shared pieces of the benchmark scripts (bench/render, bench/charts): running `ribbon`
with `-stats`, reading its statistics, the peak memory of each run and a description of
the machine. Python 3 standard library only.
"""
import json
import os
import platform
import re
import statistics
import subprocess
import tempfile
import time


class BenchError(Exception):
    """A benchmark could not be run or its output could not be read; the message says why."""


def find_tool(bin_dir, name):
    """The path of a built tool (`ribbon`, `shader`) in `bin_dir`, or BenchError."""
    path = os.path.abspath(os.path.join(bin_dir, name))
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise BenchError(f"no executable {name} in {bin_dir} (build the project first)")
    return path


# One regular expression per line of `ribbon -stats` (utilities/ribbon/main.cpp,
# printStats). Every one must match, so a change of the format fails loudly here
# instead of producing a JSON file with holes.
_NUM = r"([0-9]+(?:\.[0-9]+)?)"
_STATS_LINES = {
    "time": re.compile(rf"^\s*time\s+{_NUM} s rendering, {_NUM} s writing the displays", re.M),
    "thread_time": re.compile(r"^\s*thread time\s+(.*)$", re.M),
    "pieces": re.compile(rf"^\s*pieces\s+{_NUM} \(splits {_NUM}, eye-splits {_NUM}\)", re.M),
    "grids": re.compile(rf"^\s*grids\s+{_NUM}\s*$", re.M),
    "micropolygons": re.compile(rf"^\s*micropolygons\s+{_NUM} \(", re.M),
    "shaded_points": re.compile(rf"^\s*shaded points\s+{_NUM}\s*$", re.M),
    "culled": re.compile(rf"^\s*culled\s+{_NUM} off screen, {_NUM} hidden, {_NUM} back-facing", re.M),
    "light_runs": re.compile(rf"^\s*light runs\s+{_NUM}\s*$", re.M),
    "vm_instructions": re.compile(rf"^\s*VM instructions\s+{_NUM}\s*$", re.M),
    "nonfinite": re.compile(rf"^\s*NaN/Inf results\s+{_NUM}\s*$", re.M),
    "peak_grid_mb": re.compile(rf"^\s*peak grid memory\s+{_NUM} MB", re.M),
    "peak_mb": re.compile(rf"^\s*peak memory\s+{_NUM} MB", re.M),
}
_PHASE = re.compile(rf"([a-z][a-z ]*?) {_NUM} s")


def parse_stats(text):
    """The statistics of the last frame in `ribbon -stats` output, as a dict of numbers:
    render_seconds, write_seconds, phase_seconds {name: thread seconds}, pieces, splits,
    eye_splits, grids, micropolygons, shaded_points, culled_offscreen, culled_hidden,
    culled_backfacing, light_runs, vm_instructions, nonfinite, peak_grid_mb, peak_mb."""
    start = text.rfind("ribbon statistics")
    if start < 0:
        raise BenchError("ribbon printed no statistics (was -stats given?)")
    block = text[start:]
    found = {}
    for key, rx in _STATS_LINES.items():
        m = rx.search(block)
        if not m:
            raise BenchError(f"the statistics have no '{key}' line in the expected form:\n{block}")
        found[key] = m.groups()
    phases = {name.strip(): float(sec) for name, sec in _PHASE.findall(found["thread_time"][0])}
    if len(phases) < 6:
        raise BenchError(f"the thread-time line names {len(phases)} phases, expected 6: "
                         f"{found['thread_time'][0]}")
    ints = lambda key, i=0: int(found[key][i])  # noqa: E731
    return {
        "render_seconds": float(found["time"][0]),
        "write_seconds": float(found["time"][1]),
        "phase_seconds": phases,
        "pieces": ints("pieces"), "splits": ints("pieces", 1), "eye_splits": ints("pieces", 2),
        "grids": ints("grids"),
        "micropolygons": ints("micropolygons"),
        "shaded_points": ints("shaded_points"),
        "culled_offscreen": ints("culled"), "culled_hidden": ints("culled", 1),
        "culled_backfacing": ints("culled", 2),
        "light_runs": ints("light_runs"),
        "vm_instructions": ints("vm_instructions"),
        "nonfinite": ints("nonfinite"),
        "peak_grid_mb": float(found["peak_grid_mb"][0]),
        "peak_mb": float(found["peak_mb"][0]),
    }


def _machine_busy_seconds():
    """CPU seconds every process of the machine has used since boot (/proc/stat), or None."""
    try:
        with open("/proc/stat") as f:
            fields = f.readline().split()
    except OSError:
        return None
    if not fields or fields[0] != "cpu":
        return None
    user, nice, system, _idle, _iowait, irq, softirq, steal = (int(v) for v in fields[1:9])
    return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")


def wait_for_quiet(max_seconds, threshold=0.25, window=0.5):
    """Waits until the rest of the machine uses less than `threshold` cores over a
    `window`-second sample, for at most `max_seconds` (0: not at all). Returns the last
    load measured (None when /proc/stat cannot be read or nothing was measured)."""
    load, deadline = None, time.monotonic() + max_seconds
    while time.monotonic() < deadline:
        before = _machine_busy_seconds()
        time.sleep(window)
        after = _machine_busy_seconds()
        if before is None or after is None:
            return None
        load = (after - before) / window
        if load < threshold:
            break
    return load


def run_ribbon(ribbon, rib, threads, cwd, timeout=600, extra_args=()):
    """Renders `rib` once with `ribbon -t <threads> -stats` in folder `cwd`. Returns a dict:
    wall_seconds (the whole process: start-up, parsing, rendering, writing), cpu_seconds
    (user + system time of all its threads, from wait4), peak_rss_mb and stats
    (parse_stats). The peak resident set is ribbon's own VmHWM from -stats: the rusage
    maximum of a child is no good on Linux, which carries the parent's peak over the
    fork and exec into it (a Python script holding images would set the floor).
    other_load is the CPU the rest of the machine used meanwhile, in cores (from
    /proc/stat, less ribbon's own): above a few tenths, times are disturbed, and a
    two-thread time on two cores is no longer two threads' worth. A non-zero exit
    status, a timeout or missing statistics raise BenchError with ribbon's output."""
    cmd = [ribbon, "-t", str(threads), "-stats", *extra_args, rib]
    # The output goes to a file, not a pipe: nobody reads a pipe while we poll, and a
    # render with many warnings would block on a full one.
    with tempfile.TemporaryFile() as log:
        busy_before = _machine_busy_seconds()
        start = time.perf_counter()
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=log, stderr=subprocess.STDOUT)
        deadline = start + timeout
        # wait4 gives this child's own CPU times (RUSAGE_CHILDREN would add up every
        # child so far). Poll it so that a hung render is killed at the timeout.
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                proc.kill()
                os.wait4(proc.pid, 0)
                raise BenchError(f"{' '.join(cmd)}: no result after {timeout} s")
            time.sleep(0.002)
        wall = time.perf_counter() - start
        busy_after = _machine_busy_seconds()
        proc.returncode = 0  # reaped above; keeps Popen from waiting for it again
        log.seek(0)
        output = log.read().decode("utf-8", "replace")
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        raise BenchError(f"{' '.join(cmd)} (in {cwd}) exited with {code}:\n{output}")
    stats = parse_stats(output)
    cpu = usage.ru_utime + usage.ru_stime
    other = None
    if busy_before is not None and busy_after is not None and wall > 0:
        other = max(0.0, (busy_after - busy_before - cpu) / wall)
    return {"wall_seconds": wall, "cpu_seconds": cpu, "other_load": other,
            "peak_rss_mb": stats["peak_mb"], "stats": stats}


def best_of(runs, render, key="wall_seconds"):
    """Calls `render()` `runs` times; returns the run with the least `key` (wall_seconds
    or cpu_seconds), with every run's figures (`wall_seconds_all`, `cpu_seconds_all`,
    `peak_rss_mb_all`, `other_load_all`) and the medians (`wall_seconds_median`, `cpu_seconds_median`)."""
    return best_of_results([render() for _ in range(max(1, runs))], key)


def best_of_results(results, key="wall_seconds"):
    """best_of over runs already made (a list of run_ribbon results)."""
    best = dict(min(results, key=lambda r: r[key]))
    for name in ("wall_seconds", "cpu_seconds"):
        values = [r[name] for r in results]
        best[name + "_all"] = [round(v, 4) for v in values]
        best[name + "_median"] = statistics.median(values)
    best["peak_rss_mb_all"] = [round(r["peak_rss_mb"], 1) for r in results]
    best["other_load_all"] = [None if r["other_load"] is None else round(r["other_load"], 2)
                              for r in results]
    return best


def machine_description(source_dir, ribbon):
    """Where and with what the figures were measured: CPU model, core count, load average
    at the start, Python, the ribbon version and the source commit (when in git)."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    commit = None
    try:
        commit = subprocess.run(["git", "-C", source_dir, "rev-parse", "--short", "HEAD"],
                                stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                check=True).stdout.decode().strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    version = subprocess.run([ribbon, "-version"], stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT).stdout.decode().strip()
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "load_average_at_start": [round(x, 2) for x in os.getloadavg()],
        "python": platform.python_version(),
        "ribbon": version,
        "commit": commit,
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
    }


def write_json(path, result, tool):
    """Writes `result` as indented JSON to `path` (making its folder) and says so."""
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        json.dump(result, f, indent=2)
        f.write("\n")
    print(f"{tool}: wrote {path}")
