#!/usr/bin/python3
"""Merges bench/cpu/cpu_vs_vtk.sh's JSON files into OUT/ratio.md and OUT/ratio.json.

ratio = VTK ms / volcast ms (how many times faster volcast is). VTK's time is the smaller of
its two medians (renderWindow.Render() wall time and the mapper's own TimeToDraw), so the ratio
is the harsher of the two; volcast's is the wall time of Renderer::render (fast path,
conservative skipping, everything included). With several rounds (FILE-rN.json), each side's
time per row is its fastest round's median, and the table shows each side's spread over the
rounds (slowest / fastest).
"""
import glob
import json
import os
import sys


def main():
    out = sys.argv[1]
    vtk, vc = {}, {}
    spread_vtk, spread_vc = {}, {}

    def keep(best, spread, key, r, ms):
        spread.setdefault(key, []).append(ms(r))
        if key not in best or ms(r) < ms(best[key]):
            best[key] = r

    def vtk_ms(r):
        return min(r['wall_ms_median'], r['draw_ms_median'])

    for f in sorted(glob.glob(os.path.join(out, 'vtk-*.json'))):
        for r in json.load(open(f))['runs']:
            keep(vtk, spread_vtk, (r['mode'], r['threads'], round(r['step'], 2)), r, vtk_ms)
    for f in sorted(glob.glob(os.path.join(out, 'volcast-*.json'))):
        for r in json.load(open(f))['runs']:
            keep(vc, spread_vc, (r['mode'], r['threads'], round(r['step'], 2), r['path']), r,
                 lambda r: r['ms_median'])

    def spread(values):
        return '%d: %.2f' % (len(values), max(values) / min(values)) if values else '-'
    rows, table = [], []
    order = {'dvr': 0, 'dvr-shaded': 1, 'mip': 2, 'iso': 3}
    for key in sorted(vtk, key=lambda k: (order.get(k[0], 9), -k[1], -k[2])):
        v = vtk[key]
        vms = vtk_ms(v)
        fast = vc.get(key + ('fast',))
        ref = vc.get(key + ('reference',))
        if not fast:
            continue
        row = dict(mode=key[0], threads=key[1], step=key[2], vtk_render_ms=v['wall_ms_median'],
                   vtk_draw_ms=v['draw_ms_median'], volcast_ms=fast['ms_median'],
                   volcast_reference_ms=ref['ms_median'] if ref else None,
                   ratio=vms / fast['ms_median'], samples=fast['samples'],
                   cpu_path=fast['cpu_path'], vtk_rounds_ms=spread_vtk[key],
                   volcast_rounds_ms=spread_vc[key + ('fast',)])
        rows.append(row)
        table.append('| %s | %d | %.2f | %.1f | %.1f | %.1f | %s | %s | %s | **%.2f** |' % (
            key[0], key[1], key[2], v['wall_ms_median'], v['draw_ms_median'], fast['ms_median'],
            '%.1f' % ref['ms_median'] if ref else '-', spread(spread_vtk[key]),
            spread(spread_vc[key + ('fast',)]), vms / fast['ms_median']))
    head = ['| mode | threads | step (voxels) | VTK Render() ms | VTK TimeToDraw ms | '
            'volcast fast ms | volcast reference ms | VTK rounds: spread | volcast rounds: '
            'spread | ratio (VTK / volcast fast) |',
            '|---|---|---|---|---|---|---|---|---|---|']
    text = '\n'.join(head + table) + '\n'
    open(os.path.join(out, 'ratio.md'), 'w').write(text)
    json.dump(rows, open(os.path.join(out, 'ratio.json'), 'w'), indent=2)
    print(text)
    worst = min((r['ratio'] for r in rows), default=0)
    print('lowest ratio: %.2f (goal: >= 3)' % worst)


if __name__ == '__main__':
    main()
