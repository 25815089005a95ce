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
gas in z-slabs (gas_step_seconds), the coupling, split as the DEM is, and what they move.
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
    # volume (1 field on 100 x 5 x 80 cells) is allreduced (an allreduce moves about twice it);
    # the reaction (6 fields) goes as each rank's part to the gas's owners of its layers
    # (rank_sums.hpp): the 1/P of the grid a rank's particles reach, in a message to each of the
    # gas's slabs (at most 80) in z-slabs.
    "gas_hours": 1.0,
    # The gas in z-slabs (solver.decomposition: z_slabs, bench_gas_ranks 10 z_slabs, 22 Dec): each
    # rank assembles and solves its slab's rows and runs the light stages on its window (the slab
    # and 3 cell layers of each neighbour); what it does on the whole grid whatever its share (the
    # start-of-step copies, the end-of-step gather and halos: whole_ms) is 1.04 of a one-rank step's
    # 42.3 ms, so 0.975 of the step splits, over at most one rank per cell layer (80). Per gas step
    # the end gathers 4 fields (3 velocities, p) of 40,000 cells to every rank, each outer iteration
    # (2) exchanges 7 window vectors with both neighbours (3 layers of 500 cells), and the Krylov
    # iterations (about 12 momentum and 6 pressure per step) with the residuals take about 115
    # reductions or halo exchanges, each log2(P) latencies. (18 Dec, before the windows: 0.81 split,
    # 7 row fields gathered whole twice a step.)
    "gas_split_fraction": 0.975,
    "gas_layers": 80,
    "gas_gathered_bytes_per_step": 4 * 40_000 * 8 + 2 * 7 * 2 * 3 * 500 * 8,
    "gas_collectives_per_step": 115,
    "coupling_hours": 1.09,
    "coupling_steps": 40_000,
    "whole_set_every": 25,
    "bytes_per_gathered": 128,
    "bytes_of_grid_sums": 2 * 1 * 40_000 * 8,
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


def gas_hours(ranks, p):
    """The gas of the whole run on each rank, in z-slabs over min(ranks, gas_layers) of them."""
    if ranks == 1:
        return p["gas_hours"]
    split = min(ranks, p["gas_layers"])
    compute = p["gas_hours"] * (p["gas_split_fraction"] / split + 1.0 - p["gas_split_fraction"])
    per_step = (p["gas_gathered_bytes_per_step"] / p["bandwidth"]
                + p["gas_collectives_per_step"] * math.log2(ranks) * p["latency"])
    return compute + p["coupling_steps"] * per_step / 3600.0


def table(ranks_list, p):
    rows = []
    for ranks in ranks_list:
        fast, slow = (step_seconds(ranks, t, p) for t in p["t_particle"])
        moved = (p["particles"] * p["bytes_per_gathered"] / p["whole_set_every"] + p["bytes_of_grid_sums"]
                 + p["bytes_of_reaction"] / ranks)
        messages = min(ranks - 1, p["gas_layers"]) * p["latency"]
        gather = 0.0 if ranks == 1 else p["coupling_steps"] * (moved / p["bandwidth"] + messages)
        replicated = gas_hours(ranks, p) + p["coupling_hours"] / ranks + gather / 3600.0
        shape = grid_shape(ranks, p["width"], p["height"], p["cutoff"])
        rows.append({"ranks": ranks, "ghost_fraction": fast["ghost_fraction"], "shape": shape,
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
          "communication share  run hours (gas in z-slabs)")
    for r in rows:
        print(f"{r['ranks']:5d}  {r['shape'][0]:3d}x{r['shape'][1]:<3d} {r['ghost_fraction']:12.3f}  {r['step_ms'][0]:9.3f} .. {r['step_ms'][1]:7.3f}"
              f"           {r['hours'][0]:8.2f} .. {r['hours'][1]:6.2f}      {rows[0]['step_ms'][0] / r['step_ms'][0]:7.1f}"
              f"  {100 * r['communication_share']:5.1f} %               {r['run_hours'][0]:6.2f} .. {r['run_hours'][1]:6.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
