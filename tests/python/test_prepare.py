# tests/python: checks of the Python module, the command line's formats and the worked example.
# prepare(): a state built on another (C from A) prepares its source first beside the output,
# and a preparation interrupted mid-run resumes from its checkpoint to the bits of the run that
# was never interrupted.
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

import numpy as np  # noqa: E402
import granpack  # noqa: E402


def check(cond, what):
    if not cond:
        raise AssertionError(what)


class Interrupt(Exception):
    pass


def same_state(a, b):
    """Bit for bit: positions, velocities, spins, cell, contacts, time and step count."""
    ca, cb = a.contacts, b.contacts
    return (np.array_equal(a.positions, b.positions) and np.array_equal(a.velocities, b.velocities)
            and np.array_equal(a.angular_velocities, b.angular_velocities)
            and np.array_equal(a.cell, b.cell) and np.array_equal(ca["pairs"], cb["pairs"])
            and np.array_equal(ca["normal_force"], cb["normal_force"])
            and np.array_equal(ca["tangential_force"], cb["tangential_force"])
            and a.time == b.time and a.steps == b.steps)


def main():
    work = common.workdir()
    small = dict(n=108, seed=4)

    # C from A: the source state is prepared first, into c.source-A.h5, with A's own material
    # and C's run-wide settings.
    out_c = os.path.join(work, "c.h5")
    c = granpack.prepare("C", out_c, **small)
    src = os.path.join(work, "c.source-A.h5")
    check(os.path.exists(out_c) and os.path.exists(src), "C and its source A written")
    check(not os.path.exists(out_c + ".checkpoint.h5"), "checkpoint removed after the run")
    a = granpack.load(src)
    check("recipe A" in a.recipe and "recipe C" not in a.recipe and a.mu == 0.0
          and a.parameters["n"] == 108 and a.parameters["seed"] == 4,
          "the source is A with the run's n and seed")
    check(c.recipe.startswith(a.recipe + "; recipe C"), "C's history continues A's")
    check(abs(c.mu - 0.3) < 1e-15, "C is frictional (mu = 0.3)")
    check(granpack.analyze(c, curves=False)["equilibrium"]["all_met"], "C in equilibrium")
    # Given the source file, the same C again, bit for bit.
    c2 = granpack.prepare("C", os.path.join(work, "c2.h5"), from_file=src, **small)
    check(same_state(c, c2), "C from the given source file equals C from its own source")

    # Interrupted and resumed: the bits of the uninterrupted run.
    whole = granpack.prepare("D", os.path.join(work, "d_whole.h5"), checkpoint_s=0, **small)
    out = os.path.join(work, "d.h5")
    calls = []

    def stop_at_30(progress):
        calls.append(progress["stage"])
        if len(calls) == 30:
            raise Interrupt()

    try:
        granpack.prepare("D", out, checkpoint_s=0, progress=stop_at_30, **small)
        raise AssertionError("the interruption did not reach the caller")
    except Interrupt:
        pass
    check(not os.path.exists(out), "no output from an interrupted run")
    check(os.path.exists(out + ".checkpoint.h5"), "the checkpoint is kept")
    partial = granpack.load(out + ".checkpoint.h5")
    check(0 < partial.steps < whole.steps, "the checkpoint lies inside the run")
    resumed = granpack.prepare("D", out, checkpoint_s=0, **small)
    check(same_state(resumed, whole), "the resumed run ends bit for bit where the whole one ends")
    check(not os.path.exists(out + ".checkpoint.h5"), "checkpoint removed after the resume")

    # resume=False ignores a checkpoint; a checkpoint of other parameters is refused.
    calls.clear()
    try:
        granpack.prepare("D", out, checkpoint_s=0, progress=stop_at_30, **small)
        raise AssertionError("the second interruption did not reach the caller")
    except Interrupt:
        pass
    check(os.path.exists(out + ".checkpoint.h5"), "the second checkpoint is kept")
    try:
        granpack.prepare("D", out, n=108, seed=5)
        raise AssertionError("a checkpoint of other parameters was taken")
    except ValueError as e:
        check("other parameters" in str(e), "the refusal says why: %s" % e)
    fresh = granpack.prepare("D", out, resume=False, **small)
    check(same_state(fresh, whole), "resume=False starts over and gives the same bits")
    # Bad arguments are refused naming them, before any work.
    for bad, word in ((dict(checkpoint_s=-1.0), "checkpoint_s"), (dict(n=100), "'n'"),
                      (dict(dt_factor=0.0), "dt_factor")):
        try:
            granpack.prepare("D", os.path.join(work, "bad.h5"), **dict(small, **bad))
            raise AssertionError("accepted %s" % bad)
        except ValueError as e:
            check(word in str(e), "the refusal names %s: %s" % (word, e))
    check(not os.path.exists(os.path.join(work, "bad.h5")), "nothing written for a bad call")
    print("python prepare: C from A, resume bit for bit: ok")


if __name__ == "__main__":
    main()
