"""Readers for tests/cli/live_reading.sh: h5py opens the outputs of a run that is still writing.

  watch RUN PID   opens probes.h5 and the field file afresh, again and again, with plain
                  h5py.File(path, 'r') while process PID (the run) lives, checks that every
                  read shows complete rows only, each equal to its analytic value, and that new
                  rows appear between reads; prints how many states it saw.
  hold RUN DONE   opens both files once, checks what they hold, keeps them open until the file
                  DONE exists (the test creates it after the run has ended), then closes them.

The references are the pipeline's laws (tests/cli/data/live.yaml), not vibrobed's own output:
the shaker's displacement A sin(2 pi f t), and test/grid_pattern's f = sin(100 x) cos(100 z)
exp(-t) at the cell centres, whose y-average the void fraction map holds.
"""
import collections
import os
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import numpy as np

# tests/cli/data/live.yaml
A, F = 0.002, 5.0
BASE_DT = 1e-5                     # the run's base step (the ball's dt)
LAW_TICKS, MAP_TICKS, FIELD_TICKS = 100, 1000, 2000   # probe intervals in base steps
END_TICKS = 200000
CELLS = (20, 3, 16)                # grid_pattern cells (x, y, z); spacing 2 mm, origin 0
H = 0.002


def rows_expected(ticks):
    return END_TICKS // ticks + 1


def times(n, ticks):
    # The run's sample times are tick * base_dt, computed the same way here.
    return np.array([(k * ticks) * BASE_DT for k in range(n)])


def pattern(t):
    x = (np.arange(CELLS[0]) + 0.5) * H
    z = (np.arange(CELLS[2]) + 0.5) * H
    return np.sin(100 * x)[None, :] * np.cos(100 * z)[:, None] * np.exp(-t)   # (z, x)


class Inconsistent(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Inconsistent(what)


def read_probes(path):
    """The complete rows of probes.h5 now: returns (law rows, map frames); raises Inconsistent
    if anything read differs from its reference, OSError/KeyError if the read met an append."""
    with h5py.File(path, "r") as f:
        t = f["laws/time"][:]
        d = f["laws/shaker.displacement"][:]
        mt = f["map/time"][:]
        mv = f["map/void_fraction"][:]
    n = min(len(t), len(d))
    # A row whose time is NaN is being appended (the time is written last): not yet complete.
    while n and np.isnan(t[n - 1]):
        n -= 1
    check(not np.isnan(t[:n]).any(), "NaN time inside the laws series")
    check(np.array_equal(t[:n], times(n, LAW_TICKS)), "laws/time is not 0, 1 ms, 2 ms, ...")
    check(np.allclose(d[:n], A * np.sin(2 * np.pi * F * t[:n]), rtol=0, atol=1e-15),
          "laws/shaker.displacement differs from A sin(2 pi f t)")
    m = min(len(mt), mv.shape[0])
    while m and np.isnan(mt[m - 1]):
        m -= 1
    check(np.array_equal(mt[:m], times(m, MAP_TICKS)), "map/time is not 0, 10 ms, ...")
    for k in range(m):
        ref = pattern(mt[k]).ravel()
        check(np.allclose(mv[k], ref, rtol=0, atol=1e-14), f"map frame {k} differs from the pattern")
    return n, m


def read_fields(run):
    """Every snapshot the .xmf lists (what ParaView reads): the dataset it names exists in the
    .h5 with the shape it gives and holds the pattern at the time it gives."""
    xmf = os.path.join(run, "fields.xmf")
    grids = ET.parse(xmf).getroot().findall("./Domain/Grid/Grid")
    with h5py.File(os.path.join(run, "fields.h5"), "r") as f:
        for k, g in enumerate(grids):
            t = float(g.find("Time").get("Value"))
            check(t == (k * FIELD_TICKS) * BASE_DT, f"snapshot {k} has time {t}")
            item = g.find("Attribute/DataItem")
            file_name, dataset = item.text.strip().split(":", 1)
            check(file_name == "fields.h5", f"snapshot {k} points into {file_name}")
            dims = tuple(int(v) for v in item.get("Dimensions").split())
            data = f[dataset][:]
            check(data.shape == dims == (CELLS[2], CELLS[1], CELLS[0]), f"{dataset} has shape {data.shape}")
            check(np.allclose(data, pattern(t)[:, None, :], rtol=0, atol=1e-15), f"{dataset} differs from the pattern")
    return len(grids)


def wait_for(paths, seconds=120):
    end = time.time() + seconds
    while not all(os.path.exists(p) for p in paths):
        if time.time() > end:
            sys.exit(f"FAIL: {paths} did not appear")
        time.sleep(0.02)


def alive(pid):
    try:
        os.kill(pid, 0)
        return True
    except OSError:
        return False


def watch(run, pid):
    probes = os.path.join(run, "probes.h5")
    wait_for([probes, os.path.join(run, "fields.xmf")])
    states, raced, reads = [], collections.Counter(), 0
    while alive(pid):
        reads += 1
        try:
            n, m = read_probes(probes)
            s = read_fields(run)
        except Inconsistent as e:
            sys.exit(f"FAIL: a live read saw wrong data: {e}")
        except (OSError, KeyError, ET.ParseError):
            # Met an append (HDF5 says e.g. "addr overflow", "truncated file", "component not
            # found"): the next open sees a complete state.
            err = sys.exc_info()[1]
            raced[f"{type(err).__name__}: {err}"[:80]] += 1
            continue
        if n < rows_expected(LAW_TICKS):
            check_growth = not states or (n, m, s) >= states[-1]
            if not check_growth:
                sys.exit(f"FAIL: rows went back from {states[-1]} to {(n, m, s)}")
            if not states or (n, m, s) != states[-1]:
                states.append((n, m, s))
        time.sleep(0.05)
    if len(states) < 3:
        sys.exit(f"FAIL: only {len(states)} distinct states read during the run ({reads} reads)")
    print(f"watch: {reads} reads during the run, {len(states)} growing states, first {states[0]}, "
          f"last {states[-1]} (law rows, map frames, snapshots) of {rows_expected(LAW_TICKS)}, "
          f"{rows_expected(MAP_TICKS)}, {rows_expected(FIELD_TICKS)}; "
          f"{sum(raced.values())} met an append and were repeated: {dict(raced)}")


def hold(run, done):
    probes, fields = os.path.join(run, "probes.h5"), os.path.join(run, "fields.h5")
    wait_for([probes, fields])
    for _ in range(100):
        try:
            fp, ff = h5py.File(probes, "r"), h5py.File(fields, "r")
            rows = len(fp["laws/time"])
            snaps = len(ff)
            break
        except (OSError, KeyError):
            time.sleep(0.05)
    else:
        sys.exit("FAIL: could not open the files of the running run")
    start = time.time()
    wait_for([done], seconds=600)
    fp.close()
    ff.close()
    print(f"hold: held probes.h5 ({rows} rows when opened) and fields.h5 ({snaps} snapshots) open "
          f"for {time.time() - start:.1f} s, until after the run had ended")


if __name__ == "__main__":
    if sys.argv[1] == "watch":
        watch(sys.argv[2], int(sys.argv[3]))
    elif sys.argv[1] == "hold":
        hold(sys.argv[2], sys.argv[3])
    else:
        sys.exit("usage: live_reading.py watch RUN PID | hold RUN DONE")
