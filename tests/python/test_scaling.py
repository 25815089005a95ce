"""The scaling model of a run over ranks (python/vibrobed/scaling.py)."""
import unittest

from vibrobed import scaling


class ScalingModel(unittest.TestCase):
    def test_without_ghosts_or_messages_the_speed_up_is_the_rank_count(self):
        p = dict(scaling.DEFAULTS, cutoff=0.0, latency=0.0, t_redistribute=0.0)
        rows = scaling.table([1, 7, 96], p)
        for r in rows:
            self.assertAlmostEqual(rows[0]["step_ms"][0] / r["step_ms"][0], r["ranks"], places=9)

    def test_ghosts_of_the_peer_scene_on_two_ranks(self):
        # bench_dem_peer on 2 ranks (17 Dec) held 584 ghosts beside 10,597 owned beads: the slab
        # face's layer one cutoff (0.54 mm diameter + 0.05 mm skin) wide in the 20 mm box.
        g = scaling.ghost_fraction(2, 0.00059, 0.020)
        self.assertAlmostEqual(g * 21193 / 2, 584, delta=0.1 * 584)

    def test_a_middle_slab_has_two_faces_and_narrow_slabs_need_four_messages(self):
        self.assertAlmostEqual(scaling.ghost_fraction(3, 0.001, 0.3), 2 * 0.001 * 3 / 0.3)
        p = dict(scaling.DEFAULTS, height=1e-6)  # a flat bed: no cut along z pays, slabs only
        wide = scaling.step_seconds(96, p["t_particle"][0], p)    # slabs 2.1 mm > 0.66 mm
        narrow = scaling.step_seconds(384, p["t_particle"][0], p)  # slabs 0.52 mm < 0.66 mm
        self.assertAlmostEqual(wide["latency"], (2 + 6.584962500721156) * p["latency"])
        self.assertAlmostEqual(narrow["latency"], (4 + 8.584962500721156) * p["latency"])

    def test_the_grid_is_the_dems_choice(self):
        # As decomposition.hpp's choose_grid_shape (tests/unit/test_dem_decomposition.cpp):
        # the full case's bed, 2 ranks slabs, 24 ranks 8 x 3, 7 ranks slabs.
        self.assertEqual(scaling.grid_shape(2, 0.2, 0.06, 0.00066), (2, 1))
        self.assertEqual(scaling.grid_shape(24, 0.2, 0.06, 0.00066), (8, 3))
        self.assertEqual(scaling.grid_shape(7, 0.2, 0.06, 0.00066), (7, 1))

    def test_the_gas_splits_over_its_boxes_and_keeps_its_whole_part(self):
        # Without messages the gas on P ranks is the split part over its busiest box plus the rest
        # whole. On 2 ranks, slabs of 40 of the 80 layers, whose light stages (5.0 of 41.3 ms)
        # run on 43 (the window's 3 more): 0.975 (0.879 x 0.5 + 0.121 x 43/80) + 0.025 of one
        # rank's (bench_gas_ranks, 22 Dec: 24.5 and 26.7 ms on 2 ranks against 42.3 on one, 0.58
        # to 0.63, the messages and the wait for the slower slab included). Past 80 ranks, one per
        # layer, boxes still gain.
        p = dict(scaling.DEFAULTS, latency=0.0, bandwidth=float("inf"))
        one = scaling.gas_hours(1, p)
        light = 5.0 / 41.3
        self.assertAlmostEqual(scaling.gas_hours(2, p) / one, 0.975 * ((1 - light) * 0.5 + light * 43 / 80) + 0.025)
        self.assertLess(scaling.gas_hours(384, p), scaling.gas_hours(80, p))
        self.assertGreater(scaling.gas_hours(384, dict(scaling.DEFAULTS)), scaling.gas_hours(384, p))

    def test_the_gas_grid_is_the_solvers_choice(self):
        # As rank_slabs.cpp's gas_rank_grid (tests/unit/test_gas_rank_slabs.cpp).
        self.assertEqual(scaling.gas_rank_grid(100, 80, 2, 1.5), (1, 2))
        self.assertEqual(scaling.gas_rank_grid(100, 80, 24, 1.5), (4, 6))
        self.assertEqual(scaling.gas_rank_grid(100, 80, 96, 1.5), (8, 12))
        self.assertEqual(scaling.gas_rank_grid(100, 80, 384, 1.5), (24, 16))
        self.assertEqual(scaling.gas_rank_grid(10, 2, 7, 1.5), (7, 1))
        self.assertEqual(scaling.gas_rank_grid(2, 3, 10, 1.5), (2, 3))


if __name__ == "__main__":
    unittest.main()
