import itertools
import math

import numpy as np
import pytest

from drillsim.bit import mse_rop, pessier_torque, wear_function, worn_bit_torque
from drillsim.diagnosis import CLASSES, DysfunctionClassifier
from drillsim.indicators import mechanical_specific_energy

D = 0.2159  # bit diameter [m]


def synthetic(kind, rng, n=900, t0=300, ramp=60):
    """1 Hz traces of WOB, bit RPM, TOB and ROP with one event starting at t0."""
    t = np.arange(n)
    s = np.clip((t - t0) / ramp, 0.0, 1.0)
    wob = 1e5 * (1 + rng.normal(0, 0.02, n))
    rpm = 120.0 * (1 + rng.normal(0, 0.01, n))
    ccs = np.full(n, 60e6)
    grade = np.zeros(n)
    tob = pessier_torque(wob, rpm, 0.0, D, 1.0)
    if kind == "formation_harder":
        ccs = ccs * (1 + 0.5 * s)
    elif kind == "formation_softer":
        ccs = ccs * (1 - 0.35 * s)
    elif kind == "wear_or_balling":
        grade = 5.0 * s
        tob = worn_bit_torque(tob, grade, -0.6, 1.0)
    rop = mse_rop(wob, rpm, tob, ccs, D, 0.35, wear=wear_function(grade, 1.0))
    if kind == "vibration":
        osc = np.sin(2 * np.pi * 0.25 * t) * s
        rpm = rpm * (1 + 0.8 * osc)
        tob = tob * (1 + 0.25 * s + 0.6 * np.sin(2 * np.pi * 0.25 * t + 1.0) * s)
        rop = rop * (1 - 0.25 * s)
    return wob, rpm, tob, rop * (1 + rng.normal(0, 0.02, n))


@pytest.mark.parametrize("kind", CLASSES)
def test_classifier_recognises_each_class_without_flicker(kind, rng):
    clf = DysfunctionClassifier(D)
    out = clf.classify(*synthetic(kind, rng))
    labels = [d.label for d in out]
    runs = [labels[0]] + [b for a, b in itertools.pairwise(labels) if a != b]
    assert labels[250] == "normal"  # before the event
    if kind in ("formation_harder", "formation_softer"):
        # a formation change is an event: confirmed once, then the new rock is the baseline
        # and drilling in it is normal again -- never back and forth
        assert runs in (["normal", kind], ["normal", kind, "normal"]), runs
        assert labels.count(kind) >= clf.dwell
    else:
        # a dysfunction persists while its cause does; normal stays normal
        assert runs == (["normal"] if kind == "normal" else ["normal", kind]), runs


def test_evidence_is_reported(rng):
    clf = DysfunctionClassifier(D)
    d = clf.classify(*synthetic("formation_harder", rng))[-1]
    assert set(d.evidence) >= {"mse", "ds", "mse_ds", "doc", "mse_cv"}


@pytest.mark.parametrize(("baseline", "window"), [(60, 30), (61, 31)])
def test_evidence_medians_are_the_samples_medians(rng, baseline, window):
    # even and odd counts: the baseline and window medians and the MSE scatter
    # (1.4826 MAD / median) are numpy's of the samples fed, to the last bit
    wob, rpm, tob, rop = synthetic("normal", rng, n=baseline + window)
    clf = DysfunctionClassifier(D, window=window, baseline=baseline)
    d = clf.classify(wob, rpm, tob, rop)[-1]
    mse = np.array(
        [mechanical_specific_energy(*x, D) for x in zip(wob, rpm, tob, rop, strict=True)],
        dtype=float,
    )
    base, recent = mse[:baseline], mse[baseline:]
    med = np.median(recent)
    assert d.evidence["mse_base"] == np.median(base)
    assert d.evidence["mse"] == med / np.median(base) - 1.0
    assert d.evidence["mse_cv"] == 1.4826 * np.median(np.abs(recent - med)) / med
    assert d.evidence["rop_base"] == np.median(rop[:baseline])


def test_formation_change_rebaselines(rng):
    clf = DysfunctionClassifier(D)
    w, n, t, r = synthetic("formation_harder", rng, n=1500, t0=300)
    labels = [d.label for d in clf.classify(w, n, t, r)]
    # long after the change the harder rock is the new normal, and the evidence compares
    # with the new baseline (MSE within the change threshold of it)
    assert "formation_harder" in labels and labels[-1] == "normal"
    assert abs(clf.update(w[-1], n[-1], t[-1], r[-1]).evidence["mse"]) < 0.15


def test_off_bottom_samples_are_ignored(rng):
    clf = DysfunctionClassifier(D)
    zeros = np.zeros(500)
    out = clf.classify(zeros, zeros + 60, zeros, zeros)
    assert all(d.label == "normal" and d.evidence == {} for d in out)


def test_bad_settings():
    with pytest.raises(ValueError, match="bit_diameter"):
        DysfunctionClassifier(0.0)
    with pytest.raises(ValueError, match="same length"):
        DysfunctionClassifier(D).classify([1.0], [1.0, 2.0], [1.0], [1.0])


def test_the_baseline_is_the_documented_indicators_to_the_bit(rng):
    # the classifier's MSE, DS, MSE/DS and DOC of a sample are the public functions' values:
    # a baseline of one repeated sample has them as its medians, exactly
    from drillsim.indicators import depth_of_cut, drilling_strength, mechanical_specific_energy

    for _ in range(20):
        wob, rpm = rng.uniform(1e3, 400e3), rng.uniform(5.0, 250.0)
        tob, rop = rng.uniform(0.0, 40e3), rng.uniform(1e-5, 0.05)
        clf = DysfunctionClassifier(D, window=5, baseline=5)
        for _ in range(10):
            last = clf.update(wob, rpm, tob, rop)
        mse = mechanical_specific_energy(wob, rpm, tob, rop, D)
        doc = depth_of_cut(rop, rpm)
        ds = drilling_strength(wob, doc, D)
        base = last.evidence
        assert base["mse_base"] == mse and base["ds_base"] == ds
        assert base["doc_base"] == doc and base["mse_ds_base"] == mse / ds
        assert base["mse"] == 0.0  # the window is the baseline


def test_an_infinite_reading_is_refused_by_name():
    clf = DysfunctionClassifier(D)
    with pytest.raises(ValueError, match="wob"):
        clf.update(math.inf, 120.0, 5e3, 0.01)
