#!/usr/bin/env python3
"""bench/render: whole renders of the shared benchmark scenes, with peers' times beside them.

Renders simple.rib, displaced.rib and manyspheres.rib (../shared/bench/scenes: 640x480,
PixelSamples 4 4, standard shaders) with `ribbon -t 1` and `-t 2` in turn, --runs times
each, keeps the best of each, and writes JSON: wall seconds (best, median, every run), the
`-stats` counters and per-phase thread times of the best run, micropolygons per second,
the peak resident memory, the two-thread speedup (of the bests, and the median of the
runs made side by side) and the ratio of our one-thread time to the peers' (Pixie 2.2.6,
Aqsis 1.8.4). Then renders manyspheres.rib at 3840x2160 (4K)
once with two threads and records its peak memory, the bound docs/benchmarks.md states.

Wall seconds are the whole process (start-up, RIB parsing, shader loading, rendering,
writing the image), as the peers were timed; CPU seconds (user + system, all threads)
are kept beside them. Peak memory is ribbon's own peak resident set (VmHWM, which
`-stats` prints at the end of the frame).
"""
import argparse
import os
import re
import statistics
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pylib"))
from ribbonbench import (BenchError, best_of, best_of_results, find_tool, machine_description,  # noqa: E402
                         run_ribbon, wait_for_quiet, write_json)

SOURCE = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENES = ("simple", "displaced", "manyspheres")

# Peer medians of 5 runs on a 2-core machine like ours, same RIB files (the shared
# bench folder's README): one thread each, and Pixie with two.
PEERS_ONE_THREAD = {
    "pixie-2.2.6": {"simple": 0.34, "displaced": 0.78, "manyspheres": 1.69},
    "aqsis-1.8.4": {"simple": 0.53, "displaced": 1.95, "manyspheres": 2.91},
}
PEERS_TWO_THREADS = {"pixie-2.2.6": {"simple": 0.175, "displaced": 0.413, "manyspheres": 0.928}}


def with_format(rib_text, width, height):
    """The RIB with its one `Format` request replaced by width x height (pixel aspect 1)."""
    new, n = re.subn(r"^\s*Format\s+\S+\s+\S+\s+\S+", f"Format {width} {height} 1", rib_text,
                     count=0, flags=re.M)
    if n != 1:
        raise BenchError(f"expected one Format request in the scene, found {n}")
    return new


def summarise(run):
    """The figures of one best-of-N run that the JSON keeps."""
    s = run["stats"]
    return {
        "wall_seconds": round(run["wall_seconds"], 4),
        "wall_seconds_median": round(run["wall_seconds_median"], 4),
        "wall_seconds_all": run["wall_seconds_all"],
        "cpu_seconds": round(run["cpu_seconds"], 4),
        "other_load": None if run["other_load"] is None else round(run["other_load"], 2),
        "other_load_all": run["other_load_all"],
        "render_seconds": s["render_seconds"],
        "write_seconds": s["write_seconds"],
        "phase_thread_seconds": s["phase_seconds"],
        "grids": s["grids"],
        "micropolygons": s["micropolygons"],
        "shaded_points": s["shaded_points"],
        "micropolygons_per_second": round(s["micropolygons"] / run["wall_seconds"]),
        "micropolygons_per_render_second": round(s["micropolygons"] / s["render_seconds"])
        if s["render_seconds"] > 0 else None,
        "peak_rss_mb": run["peak_rss_mb"],
        "peak_rss_mb_all": run["peak_rss_mb_all"],
        "peak_grid_memory_mb": s["peak_grid_mb"],
        "nonfinite": s["nonfinite"],
    }


def bench_scene(ribbon, rib, work, runs, timeout, quiet_wait):
    """One and two threads, run in turn (the order swapped every time) so that a change in
    the machine's load reaches both alike: the best run of each, and the speedup both as
    the ratio of the bests and as the median of the ratios of the runs made together."""
    os.makedirs(work, exist_ok=True)
    out = {}
    made = {1: [], 2: []}
    pairs = []
    for i in range(max(1, runs)):
        got = {}
        for threads in ((1, 2) if i % 2 == 0 else (2, 1)):
            wait_for_quiet(quiet_wait)
            got[threads] = run_ribbon(ribbon, rib, threads, work, timeout)
            made[threads].append(got[threads])
        pairs.append(got[1]["wall_seconds"] / got[2]["wall_seconds"])
    for threads in (1, 2):
        best = best_of_results(made[threads])
        out[f"threads_{threads}"] = summarise(best)
        print(f"  -t {threads}: best {best['wall_seconds']:.3f} s of {best['wall_seconds_all']}, "
              f"{best['stats']['micropolygons']} micropolygons, peak {best['peak_rss_mb']:.1f} MB, "
              f"other load {best['other_load'] or 0:.2f} cores",
              flush=True)
    t1, t2 = out["threads_1"]["wall_seconds"], out["threads_2"]["wall_seconds"]
    out["speedup_2_threads"] = round(t1 / t2, 3)
    out["speedup_2_threads_paired"] = [round(v, 3) for v in pairs]
    out["speedup_2_threads_paired_median"] = round(statistics.median(pairs), 3)
    # Two threads on two cores need both: with other work running, the speedup is not ours.
    loads = [out[k]["other_load"] for k in ("threads_1", "threads_2")]
    out["quiet_machine"] = all(v is not None and v < 0.25 for v in loads)
    out["speedup_2_threads_median"] = round(
        out["threads_1"]["wall_seconds_median"] / out["threads_2"]["wall_seconds_median"], 3)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", required=True, help="the build's bin folder (ribbon)")
    parser.add_argument("--scenes", default=os.path.join(SOURCE, "..", "shared", "bench", "scenes"),
                        help="folder of simple.rib, displaced.rib, manyspheres.rib")
    parser.add_argument("--out", required=True, help="JSON file to write")
    parser.add_argument("--work", help="scratch folder for the images (default: beside --out)")
    parser.add_argument("--runs", type=int, default=5, help="runs per setting; the best is kept")
    parser.add_argument("--timeout", type=float, default=600, help="seconds per render")
    parser.add_argument("--no-4k", action="store_true", help="skip the 3840x2160 memory render")
    parser.add_argument("--quiet-wait", type=float, default=0, metavar="SECONDS",
                        help="before each run, wait up to this long for the rest of the "
                             "machine to use under a quarter of a core (default 0: no wait)")
    args = parser.parse_args()

    try:
        ribbon = find_tool(args.bin, "ribbon")
        work = os.path.abspath(args.work or os.path.join(os.path.dirname(os.path.abspath(args.out)),
                                                         "render-work"))
        result = {
            "benchmark": "bench/render",
            "machine": machine_description(SOURCE, ribbon),
            "runs_per_setting": args.runs,
            "quiet_wait_seconds": args.quiet_wait,
            "peers_one_thread_seconds": PEERS_ONE_THREAD,
            "peers_two_threads_seconds": PEERS_TWO_THREADS,
            "scenes": {},
        }
        for name in SCENES:
            rib = os.path.abspath(os.path.join(args.scenes, name + ".rib"))
            if not os.path.isfile(rib):
                raise BenchError(f"no scene {rib} (give --scenes)")
            print(f"== {name}", flush=True)
            scene = bench_scene(ribbon, rib, os.path.join(work, name), args.runs, args.timeout,
                                args.quiet_wait)
            t1 = scene["threads_1"]["wall_seconds"]
            t1m = scene["threads_1"]["wall_seconds_median"]
            t2 = scene["threads_2"]["wall_seconds"]
            scene["ratio_to_peers_one_thread"] = {
                peer: round(t1 / times[name], 3) for peer, times in PEERS_ONE_THREAD.items()}
            scene["ratio_to_peers_one_thread_median"] = {
                peer: round(t1m / times[name], 3) for peer, times in PEERS_ONE_THREAD.items()}
            scene["ratio_to_peers_two_threads"] = {
                peer: round(t2 / times[name], 3) for peer, times in PEERS_TWO_THREADS.items()}
            result["scenes"][name] = scene
            print(f"  speedup {scene['speedup_2_threads']}x (paired median "
                  f"{scene['speedup_2_threads_paired_median']}x), vs peers (1 thread) "
                  f"{scene['ratio_to_peers_one_thread']}", flush=True)

        if not args.no_4k:
            print("== manyspheres at 3840x2160", flush=True)
            with open(os.path.join(args.scenes, "manyspheres.rib")) as f:
                text = with_format(f.read(), 3840, 2160)
            folder = os.path.join(work, "manyspheres-4k")
            os.makedirs(folder, exist_ok=True)
            rib4k = os.path.join(folder, "manyspheres-4k.rib")
            with open(rib4k, "w") as f:
                f.write(text)
            wait_for_quiet(args.quiet_wait)
            run = best_of(1, lambda: run_ribbon(ribbon, rib4k, 2, folder, args.timeout))
            big = summarise(run)
            small = result["scenes"]["manyspheres"]["threads_2"]
            big["format"] = [3840, 2160]
            big["threads"] = 2
            big["peak_rss_ratio_to_640x480"] = round(big["peak_rss_mb"] / small["peak_rss_mb"], 2)
            # The memory that grows with the image: the slope between the two sizes.
            extra_pixels = 3840 * 2160 - 640 * 480
            big["peak_rss_bytes_per_extra_pixel"] = round(
                (big["peak_rss_mb"] - small["peak_rss_mb"]) * 1024 * 1024 / extra_pixels, 1)
            result["manyspheres_4k"] = big
            print(f"  {big['wall_seconds']:.2f} s, peak {big['peak_rss_mb']:.1f} MB "
                  f"({big['peak_rss_ratio_to_640x480']}x the 640x480 render)", flush=True)
    except BenchError as e:
        print(f"render_bench: error: {e}", file=sys.stderr)
        return 1

    write_json(args.out, result, "render_bench")
    return 0


if __name__ == "__main__":
    sys.exit(main())
