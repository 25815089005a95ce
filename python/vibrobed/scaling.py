"""A scaling model of one run over many ranks (issue 13), from measured per-rank costs.

The DEM splits the box into slabs along x (components/particles/dem/decomposition.hpp). Per rank
and DEM step it costs

    t(P) = (N/P) (1 + g) t_p                 the contacts and the integration, ghosts included
         + (N/P) t_r / r                     the redistribution at rebuilds, every r steps
         + m a + log2(P) a                   the ghost messages (m of them) and the box's allgather
         + g (N/P) b / B                     the ghost states (b = 72 bytes each) over a link of B bytes/s

with g the ghost fraction of the busiest subdomain: 2 w P / L for slabs of width L / P (w P / L on 2
ranks; w = 2 r_max + skin, the cutoff), (1 + g_x)(1 + g_z) - 1 for the boxes of a grid of columns x
rows (the bed H high; the DEM picks the grid with the fewest ghosts); m = 2 messages along slabs, 8
around a box. A ghost costs about
what an owned particle costs: its row is computed in full.

    PYTHONPATH=python python3 -m vibrobed.scaling                 # the full case's DEM
    PYTHONPATH=python python3 -m vibrobed.scaling --ranks 2,4 --particles 21193 --width 0.02 --steps 3000

Every input has a command-line option; the defaults and where they were measured are in
DEFAULTS (README, "One run over many ranks"). The last column adds the rest of a coupled run: the
gas in boxes along x and z (gas_hours), the coupling, split as the DEM is, and what they move.
"""
import argparse
import math

DEFAULTS = {
    # The full case (pipelines/paper/): free particles, box width (m), DEM steps of 8 s at 1e-5 s.
    "particles": 1_066_671,
    "width": 0.200,
    # The bed's height (the fill, about 60 mm), for cutting along z as well (a grid of boxes).
    "height": 0.060,
    "steps": 800_000,
    # Cutoff: the largest diameter (0.6 mm) plus the skin (about 0.1 d).
    "cutoff": 0.00066,
    # Seconds per particle-step on one core: the bubbling bed 1/2.67e7 (bench_dem_moving, 22 Dec,
    # AVX-512), a dense bed 1/1.0e7 (the column's settled bed under a gentle flow, 22 Dec:
    # 1.1e7, 1.04e7, 9.7e6 beside other work; README "What the full case costs"): both ends.
    "t_particle": [1.0 / 2.67e7, 1.0 / 1.0e7],
    # Redistribution per particle at a rebuild: 0.033-0.037 s over 11 rebuilds of 10,600 particles
    # a rank (bench_dem_peer on 2 ranks, 22 Dec, after the staying particles were no longer copied
    # as records: 0.076-0.083 s before; 0.071 s over 14 rebuilds on 17 Dec); rebuilds every 20
    # steps at 1e-5 s in a moving bed.
    "t_redistribute": 0.035 / 11 / 10_600,
    "rebuild_interval": 20,
    # Network (assumed, typical of a cluster's InfiniBand): latency per message, bandwidth.
    "latency": 5e-6,
    "bandwidth": 5e9,
    "bytes_per_ghost": 72,
    # The gas and the coupling, split as the DEM is (README, "What the full case costs", chosen
    # settings, 22 Dec: gas 1.0 h at a bubbling bed's 3.6 outer iterations per step, coupling
    # 1.09 h on one thread). At
    # each of the 40,000 coupling steps the particles and their forces pass as each rank's share,
    # in place (ParticleSet::share): nothing of them moves. The whole set (16 doubles a free
    # particle) goes to every rank only where its energy and height are read, every 25 coupling
    # steps in the paper's pipelines (monitors every 0.005 s). At every coupling step the solid
    # volume (1 field on 100 x 5 x 80 cells) goes as each rank's part to the ranks whose gas
    # windows it reaches, the reaction (6 fields) to the owners of its nodes (rank_sums.hpp):
    # the 1/P of the grid a rank's particles reach, in a message to each of the few gas boxes
    # about them (before 22 Dec's read boxes the solid volume was allreduced, twice the field).
    "gas_hours": 1.0,
    # The gas in boxes (solver.decomposition: boxes, the paper scene's setting; on 2 and 3 ranks
    # the grid it picks is slabs along z, bench_gas_ranks 10 z_slabs, 22 Dec): each rank assembles
    # and solves its box's rows and runs the light stages on its window (the box and 3 cell layers
    # of each neighbour along x and z, corners included); what it does on the whole grid whatever
    # its share (the start-of-step copies, the end-of-step gather and halos: whole_ms) is 1.04 of a
    # one-rank step's 42.3 ms, so 0.975 of the step splits, over at most one rank per cell of the
    # x-z plane (100 x 80). Of the split part the light stages (other_ms less whole_ms: 5.0 of 41.3
    # ms) scale with the window's cells, the assembly and the solves with the box's. Per gas step
    # the end gathers 4 fields (3 velocities, p) of 40,000 cells to every rank, each outer
    # iteration (2) exchanges 7 window vectors with the neighbours (3 layers along each cut face),
    # (the end's gather: whole only every 25th step, where the monitors read the gas; the other
    # steps end with each rank's window and the cells about its particles current, about its own
    # box's again, 5 fields),
    # and the Krylov iterations (about 12 momentum and 6 pressure per step) with the residuals take
    # about 115 reductions or halo exchanges, each log2(P) latencies. (18 Dec, before the windows:
    # 0.81 split, 7 row fields gathered whole twice a step.)
    "gas_split_fraction": 0.975,
    "gas_light_fraction": 5.0 / 41.3,
    "gas_cells_xz": [100, 80],
    "gas_cells_y": 5,
    "gas_window_layers": 3,
    "gas_x_cut_weight": 1.5,
    "gas_gathered_bytes_per_step": 5 * 40_000 * 8,
    "gas_whole_every": 25,
    "gas_outer_iterations": 2,
    "gas_window_vectors": 7,
    "gas_collectives_per_step": 115,
    "coupling_hours": 1.09,
    "coupling_steps": 40_000,
    "whole_set_every": 25,
    "bytes_per_gathered": 128,
    "bytes_of_solid_volume": 1 * 40_000 * 8,
    "bytes_of_reaction": 6 * 40_000 * 8,
}


def ghost_fraction(ranks, cutoff, width):
    """Ghosts per owned particle on the busiest rank of slabs: a middle slab has two faces, either
    slab of two ranks one."""
    faces = 0 if ranks == 1 else (1 if ranks == 2 else 2)
    return faces * cutoff * ranks / width


def grid_shape(ranks, width, height, cutoff):
    """Columns x rows as the DEM chooses them (decomposition.hpp, choose_grid_shape): the fewest
    ghosts per owned particle of an interior box, ties to more columns."""
    best, best_g = (ranks, 1), math.inf
    for columns in range(ranks, 0, -1):
        if ranks % columns:
            continue
        rows = ranks // columns
        g = (2 * cutoff * columns / width if columns > 1 else 0.0) + (2 * cutoff * rows / height if rows > 1 else 0.0)
        if g < best_g - 1e-12:
            best, best_g = (columns, rows), g
    return best


def box_ghost_fraction(ranks, p):
    """Ghosts per owned particle of the busiest box of the chosen grid (slabs when it has one row)."""
    columns, rows = grid_shape(ranks, p["width"], p["height"], p["cutoff"])
    if rows == 1:
        return ghost_fraction(ranks, p["cutoff"], p["width"]), columns, rows
    gx = 0.0 if columns == 1 else (1 if columns == 2 else 2) * p["cutoff"] * columns / p["width"]
    gz = (1 if rows == 2 else 2) * p["cutoff"] * rows / p["height"]
    # A box's ghost shell: the two directions' layers and the corners between them.
    return (1 + gx) * (1 + gz) - 1, columns, rows


def step_seconds(ranks, t_particle, p):
    """Seconds per DEM step on each of `ranks` ranks (the slowest, with counts balanced)."""
    n = p["particles"] / ranks
    g, columns, rows = box_ghost_fraction(ranks, p)
    # Ghosts from each neighbour: 2 along a line of slabs, 8 around a box (4 beyond narrow slabs).
    messages = 0 if ranks == 1 else (8 if rows > 1 else (2 if p["width"] / ranks >= p["cutoff"] else 4))
    compute = n * (1.0 + g) * t_particle
    redistribute = 0.0 if ranks == 1 else n * p["t_redistribute"] / p["rebuild_interval"]
    latency = 0.0 if ranks == 1 else (messages + math.log2(ranks)) * p["latency"]
    volume = 0.0 if ranks == 1 else g * n * p["bytes_per_ghost"] / p["bandwidth"]
    return {"ghost_fraction": g, "compute": compute, "redistribute": redistribute, "latency": latency,
            "volume": volume, "total": compute + redistribute + latency + volume}


def gas_rank_grid(nx, nz, ranks, weight):
    """Columns x rows of the gas's boxes (components/gas/rank_slabs.cpp, gas_rank_grid): the most
    boxes, then the least halo of the busiest box (an x-cut face weighted `weight`), then fewer
    columns."""
    best, best_h = (1, 1), 0.0
    for cx in range(1, min(ranks, nx) + 1):
        cz = min(ranks // cx, nz)
        if cz < 1:
            continue
        wide, tall = -(-nx // cx), -(-nz // cz)
        h = ((2 if cx > 2 else 1) * weight * tall if cx > 1 else 0.0) + ((2 if cz > 2 else 1) * wide if cz > 1 else 0.0)
        if cx * cz > best[0] * best[1] or (cx * cz == best[0] * best[1] and h < best_h):
            best, best_h = (cx, cz), h
    return best


def gas_box(ranks, p):
    """The busiest gas box: (columns, rows), its share of the cells, its window's share."""
    nx, nz = p["gas_cells_xz"]
    cx, cz = gas_rank_grid(nx, nz, ranks, p["gas_x_cut_weight"])
    wide, tall = -(-nx // cx), -(-nz // cz)
    w = p["gas_window_layers"]
    win_x = min(nx, wide + (0 if cx == 1 else (w if cx == 2 else 2 * w)))
    win_z = min(nz, tall + (0 if cz == 1 else (w if cz == 2 else 2 * w)))
    return (cx, cz), wide * tall / (nx * nz), win_x * win_z / (nx * nz), (wide, tall)


def gas_hours(ranks, p):
    """The gas of the whole run on each rank, in the boxes gas_rank_grid picks for `ranks`."""
    if ranks == 1:
        return p["gas_hours"]
    (cx, cz), own, window, (wide, tall) = gas_box(ranks, p)
    light = p["gas_light_fraction"]
    split = p["gas_split_fraction"] * ((1.0 - light) * own + light * window)
    compute = p["gas_hours"] * (split + 1.0 - p["gas_split_fraction"])
    # The windows' exchanges: 3 layers along each cut face of the busiest box, and its corners.
    faces_x = 0 if cx == 1 else (1 if cx == 2 else 2)
    faces_z = 0 if cz == 1 else (1 if cz == 2 else 2)
    w, ny = p["gas_window_layers"], p["gas_cells_y"]
    window_cells = ny * w * (faces_x * tall + faces_z * wide + faces_x * faces_z * w)
    neighbours = faces_x + faces_z + faces_x * faces_z
    window_bytes = p["gas_outer_iterations"] * p["gas_window_vectors"] * 2 * window_cells * 8
    view_bytes = p["gas_gathered_bytes_per_step"] * own  # the cells about the rank's particles
    gathered = p["gas_gathered_bytes_per_step"] / p["gas_whole_every"] + view_bytes
    per_step = ((gathered + window_bytes) / p["bandwidth"]
                + (p["gas_collectives_per_step"] * math.log2(ranks)
                   + p["gas_outer_iterations"] * p["gas_window_vectors"] * neighbours) * p["latency"])
    return compute + p["coupling_steps"] * per_step / 3600.0


def table(ranks_list, p):
    rows = []
    for ranks in ranks_list:
        fast, slow = (step_seconds(ranks, t, p) for t in p["t_particle"])
        moved = (p["particles"] * p["bytes_per_gathered"] / p["whole_set_every"]
                 + (p["bytes_of_solid_volume"] + p["bytes_of_reaction"]) / ranks)
        (cx, cz), _, _, _ = gas_box(ranks, p)
        messages = min(ranks - 1, 9) * p["latency"]  # the reaction's parts to the owners of the boxes its particles reach
        gather = 0.0 if ranks == 1 else p["coupling_steps"] * (moved / p["bandwidth"] + messages)
        replicated = gas_hours(ranks, p) + p["coupling_hours"] / ranks + gather / 3600.0
        shape = grid_shape(ranks, p["width"], p["height"], p["cutoff"])
        rows.append({"ranks": ranks, "ghost_fraction": fast["ghost_fraction"], "shape": shape, "gas_shape": (cx, cz),
                     "gas_hours": gas_hours(ranks, p),
                     "run_hours": (p["steps"] * fast["total"] / 3600.0 + replicated,
                                   p["steps"] * slow["total"] / 3600.0 + replicated),
                     "step_ms": (1e3 * fast["total"], 1e3 * slow["total"]),
                     "hours": (p["steps"] * fast["total"] / 3600.0, p["steps"] * slow["total"] / 3600.0),
                     "communication_share": (fast["latency"] + fast["volume"] + fast["redistribute"]) / fast["total"]})
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m vibrobed.scaling", description=__doc__.split("\n")[0])
    ap.add_argument("--ranks", default="1,24,96,384")
    for key in ("particles", "width", "steps", "cutoff", "latency", "bandwidth", "rebuild_interval"):
        ap.add_argument("--" + key.replace("_", "-"), type=float, default=None)
    a = ap.parse_args(argv)
    p = dict(DEFAULTS)
    for key in ("particles", "width", "steps", "cutoff", "latency", "bandwidth", "rebuild_interval"):
        if getattr(a, key) is not None:
            p[key] = getattr(a, key)
    rows = table([int(x) for x in a.ranks.split(",")], p)
    print("ranks  grid    ghosts/owned  ms per step (bubbling .. dense)  DEM hours (bubbling .. dense)  speed-up  "
          "communication share  gas boxes  gas hours  run hours")
    for r in rows:
        print(f"{r['ranks']:5d}  {r['shape'][0]:3d}x{r['shape'][1]:<3d} {r['ghost_fraction']:12.3f}  {r['step_ms'][0]:9.3f} .. {r['step_ms'][1]:7.3f}"
              f"           {r['hours'][0]:8.2f} .. {r['hours'][1]:6.2f}      {rows[0]['step_ms'][0] / r['step_ms'][0]:7.1f}"
              f"  {100 * r['communication_share']:5.1f} %              {r['gas_shape'][0]:3d}x{r['gas_shape'][1]:<3d}  {r['gas_hours']:8.3f}"
              f"  {r['run_hours'][0]:6.2f} .. {r['run_hours'][1]:6.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
