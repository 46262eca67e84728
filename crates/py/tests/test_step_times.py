"""A step time per step from Python: `Walker.command(..., step_ms=...)` and a scenario's
`[[step]] step_ms`, mixed from the built-in H6 library's pace families."""

import pytest

import gaitmix


def played(w):
    """Ticks until nothing is queued after the step playing."""
    while w.queued > 0:
        w.ticks(50)


def test_each_command_takes_its_own_step_time():
    w = gaitmix.Walker()
    start = w.command(60.0)
    played(w)
    assert abs(start.duration - 1.2) < 1e-9, "the start step keeps [walk]'s 1.2 s"
    for ms, fp in [(800.0, (120.0, 0.0, 0.0)), (950.0, (100.0, 40.0, 12.0)), (1100.0, (80.0, 0.0, -7.0))]:
        s = w.command(*fp, step_ms=ms)
        played(w)
        # A whole number of 1 ms samples: the step time to the millisecond.
        assert abs(s.duration - ms * 1e-3) <= 1e-3 + 1e-9, (ms, s.duration)
    # Beyond the families: refused, the walker unchanged.
    queued = w.queued
    with pytest.raises(gaitmix.StepError, match="outside the pattern library's pace families"):
        w.command(80.0, step_ms=1500.0)
    assert w.queued == queued


def test_a_scenario_gives_each_step_its_step_ms():
    sc = gaitmix.Scenario.parse(
        "[[step]]\nforward_mm = 60\n[[step]]\nforward_mm = 100\nstep_ms = 850\n"
    )
    assert sc.step_ms == [None, 850.0]
    assert gaitmix.Scenario.parse('[[input]]\nt_s = 0\nforward = 0.5\n').step_ms is None
    with pytest.raises(gaitmix.ScenarioError, match="step_ms"):
        gaitmix.Scenario.parse("[[step]]\nforward_mm = 60\nstep_ms = -5\n")
