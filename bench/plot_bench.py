#!/usr/bin/python3
"""Figures of `volcast bench` (the seed's Figs. 6.6-6.9 and the pipeline's own) from bench.json.

usage: /usr/bin/python3 bench/plot_bench.py RESULTS_DIR   (reads RESULTS_DIR/bench.json,
writes RESULTS_DIR/*.png). Uses Debian's python3-matplotlib; draws on a machine without a GPU.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def ok(r):
    return isinstance(r, dict) and "error" not in r and r.get("frames", 0) > 0


def title(bench, what):
    return f"{what}\n{bench['device']} - {bench['date'][:10]}"


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote", path)


def stage_times(bench, out):
    rows = [r for r in bench["results"].get("datasets", []) if ok(r)]
    names = list(dict.fromkeys(r["dataset"] for r in rows))
    if not names:
        return
    pick = {(r["dataset"], r["variant"]): r for r in rows}
    series = [
        ("stage 1, CPU (wall)", lambda d: pick.get((d, "conservative/cpu"), {}).get("stage1Ms")),
        ("stage 2, GPU (busy)", lambda d: pick.get((d, "conservative/cpu"), {}).get("stage2Ms")),
        ("stage 1, GPU kernel", lambda d: pick.get((d, "conservative/gpu"), {}).get("stage1Ms")),
        ("frame, pipelined", lambda d: pick.get((d, "conservative/cpu"), {}).get("frameMs")),
        ("frame, serial", lambda d: pick.get((d, "conservative/cpu-serial"), {}).get("frameMs")),
        ("frame, GPU stage 1", lambda d: pick.get((d, "conservative/gpu"), {}).get("frameMs")),
        ("frame, no skipping", lambda d: pick.get((d, "none"), {}).get("frameMs")),
    ]
    fig, ax = plt.subplots(figsize=(11, 4.8))
    w = 0.8 / len(series)
    for i, (label, f) in enumerate(series):
        xs = [j + (i - len(series) / 2 + 0.5) * w for j in range(len(names))]
        ys = [f(d) or 0 for d in names]
        ax.bar(xs, ys, w, label=label)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names)
    ax.set_ylabel("ms")
    ax.set_yscale("log")
    ax.legend(fontsize=8, ncol=2)
    ax.set_title(title(bench, f"Stage 1 vs stage 2 (Fig. 6.6), {bench['image']}^2, conservative"))
    save(fig, out, "fig66_stage_times.png")


def timelines(bench, out):
    for name, tl in bench.get("timelines", {}).items():
        units = tl.get("units", [])
        if not units:
            continue
        fr = tl["frame"]
        workers = max(1, fr.get("workers", 1))
        fig, ax = plt.subplots(figsize=(11, 0.35 * (workers + 3) + 1.6))
        for u in units:
            if u["worker"] >= 0:
                ax.broken_barh([(u["buildStartMs"], u["buildEndMs"] - u["buildStartMs"])],
                               (u["worker"] + 2 - 0.4, 0.8), color="tab:blue")
            if u["launched"]:
                ax.broken_barh([(u["copyStartMs"], max(u["copyEndMs"] - u["copyStartMs"], 1e-3))],
                               (1 - 0.4, 0.8), color="tab:green")
                ax.broken_barh([(u["kernelStartMs"], u["kernelEndMs"] - u["kernelStartMs"])],
                               (0 - 0.4, 0.8), color="tab:orange", alpha=0.6)
        ax.set_yticks(range(workers + 2))
        ax.set_yticklabels(["GPU render", "copies"] + [f"CPU worker {w}" for w in range(workers)],
                           fontsize=7)
        ax.set_xlabel("ms since the frame started")
        ax.set_title(title(bench, f"{name}: one pipelined frame, {fr['units']} units of "
                                  f"{fr['unitTiles']} tiles; GPU waited {fr['gpuWaitMs']:.2f} ms, "
                                  f"overlap {100 * fr['overlapFraction']:.0f}%"), fontsize=9)
        save(fig, out, f"fig66_timeline_{name}.png")


def sweep(bench, out, key, xlabel, fname, what):
    rows = [r for r in bench["results"].get(key, []) if ok(r)]
    if not rows:
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for variant, label in [("none", "no skipping"), ("conservative/cpu", "stage 1 on CPU, pipelined"),
                           ("conservative/gpu", "stage 1 on GPU")]:
        pts = sorted((r["size"], r["fps"]) for r in rows if r["variant"] == variant)
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=label)
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("frames per second (host wall time, image download included)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title(bench, what), fontsize=9)
    save(fig, out, fname)


def gpu_vs_cpu(bench, out):
    rows = bench["results"].get("cpu", [])
    rows = [r for r in rows if ok(r.get("gpuBest")) and (ok(r.get("cpuNone")) or ok(r.get("cpuConservative")))]
    if not rows:
        return
    names = [r["dataset"] for r in rows]
    cpu = [min(x["frameMs"] for x in (r["cpuNone"], r["cpuConservative"]) if ok(x)) for r in rows]
    gpu = [r["gpuBest"]["frameMs"] for r in rows]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    xs = range(len(names))
    ax.bar([x - 0.2 for x in xs], cpu, 0.4, label=f"CPU backend ({bench['cpu']}, all cores)")
    ax.bar([x + 0.2 for x in xs], gpu, 0.4, label="GPU (best variant)")
    for x, c, g in zip(xs, cpu, gpu):
        ax.text(x, max(c, g) * 1.15, f"{c / g:.0f}x", ha="center", fontsize=8)
    ax.set_xticks(list(xs))
    ax.set_xticklabels(names)
    ax.set_yscale("log")
    ax.set_ylabel("ms per frame (512^2)")
    ax.legend(fontsize=8)
    ax.set_title(title(bench, "GPU vs CPU (Fig. 6.9)"), fontsize=9)
    save(fig, out, "fig69_gpu_vs_cpu.png")


def skipping(bench, out):
    rows = [r for r in bench["results"].get("datasets", []) if ok(r)]
    names = list(dict.fromkeys(r["dataset"] for r in rows))
    variants = ["none", "corners/cpu", "corners/gpu", "conservative/cpu", "conservative/gpu",
                "conservative/reuse"]
    if not names:
        return
    pick = {(r["dataset"], r["variant"]): r for r in rows}
    fig, ax = plt.subplots(figsize=(11, 4.5))
    w = 0.8 / len(variants)
    for i, v in enumerate(variants):
        xs = [j + (i - len(variants) / 2 + 0.5) * w for j in range(len(names))]
        ax.bar(xs, [pick.get((d, v), {}).get("frameMs", 0) for d in names], w, label=v)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels(names)
    ax.set_yscale("log")
    ax.set_ylabel("ms per frame")
    ax.legend(fontsize=8, ncol=3)
    ax.set_title(title(bench, f"Each skipping variant vs none, {bench['image']}^2"), fontsize=9)
    save(fig, out, "skipping_variants.png")


def balance(bench, out):
    b = bench["results"].get("balance")
    if not b or not b.get("rows"):
        return
    rows = b["rows"]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot([r["threads"] for r in rows], [r["stage1RaysPerS"] / 1e6 for r in rows], "o-",
            label="CPU stage 1 (region traversals/s)")
    gpu = [r["gpuRegionsPerS"] / 1e6 for r in rows if r["gpuRegionsPerS"] > 0]
    if gpu:
        ax.axhline(sum(gpu) / len(gpu), color="tab:orange", label="GPU stage 2 consumes (regions/s)")
    if b.get("gpuStage1RaysPerS", 0) > 0:
        ax.axhline(b["gpuStage1RaysPerS"] / 1e6, color="tab:green", linestyle="--",
                   label="GPU stage 1 (traversals/s)")
    ax.set_xlabel("stage-1 threads")
    ax.set_ylabel("million per second")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title(bench, f"Balance ({b['dataset']}, {bench['image']}^2)"), fontsize=9)
    save(fig, out, "balance_threads.png")


def units(bench, out):
    rows = [r for r in bench["results"].get("units", [])
            if ok(r) and r.get("requestedStreams", 0) == 0 and r.get("regionSize") == 4]
    rows = [r for r in rows if r.get("requestedUnitTiles", 0) > 0]
    if not rows:
        return
    rows.sort(key=lambda r: r["unitTiles"])
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot([r["unitTiles"] for r in rows], [r["frameMs"] for r in rows], "o-", label="frame ms")
    ax.plot([r["unitTiles"] for r in rows], [r["gpuWaitMs"] for r in rows], "s--",
            label="GPU waiting ms")
    ax.set_xscale("log", base=2)
    ax.set_xlabel("tiles per unit")
    ax.set_ylabel("ms")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title(bench, "Unit size (stage 1 on the CPU)"), fontsize=9)
    save(fig, out, "unit_size.png")


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 1
    out = sys.argv[1]
    with open(os.path.join(out, "bench.json")) as f:
        bench = json.load(f)
    stage_times(bench, out)
    timelines(bench, out)
    sweep(bench, out, "volume", "volume side (voxels)", "fig67_volume_size.png",
          f"fps vs volume size (Fig. 6.7), phantom, {bench['image']}^2")
    sweep(bench, out, "screen", "image side (pixels)", "fig68_screen_size.png",
          "fps vs screen size (Fig. 6.8)")
    gpu_vs_cpu(bench, out)
    skipping(bench, out)
    balance(bench, out)
    units(bench, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
