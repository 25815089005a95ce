"""Read vibrobed results in Python (h5py and numpy only; matplotlib for vibrobed.plot).

    import vibrobed
    run = vibrobed.open_run("results/demo")
    h = run.probes["bed"]["bed_height"]          # numpy array, one value per sample
    t, units = run.probes["bed"].time, run.probes["bed"].units["bed_height"]
    frame = run.frames["frames"][-1]             # the last void-fraction frame, (nz, nx)

See README.md ("Reading results in Python") for the whole interface.
"""

from .run import (  # noqa: F401
    FieldSeries,
    Frames,
    ParticleSeries,
    ParticleSnapshot,
    Probe,
    Run,
    Sweep,
    open_run,
    open_sweep,
    parse_pipeline,
)

__all__ = [
    "open_run",
    "open_sweep",
    "parse_pipeline",
    "Run",
    "Probe",
    "Frames",
    "FieldSeries",
    "ParticleSeries",
    "ParticleSnapshot",
    "Sweep",
]
