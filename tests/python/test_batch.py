"""evaluate_batch: the same numbers as a loop of evaluate, threads without the GIL."""
import threading
import time

import numpy as np
import pytest

import railopt

KEYS = ["control.cv", "control.ca"]


def designs(count, seed=7):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(0.0, 30000.0, count), rng.uniform(0.0, 3000.0, count)])


def test_a_batch_on_two_threads_equals_a_loop_of_evaluate(vehicle):
    points = designs(24)
    batch = vehicle.evaluate_batch(points, keys=KEYS, threads=2)
    names = vehicle.metric_names()
    assert batch.shape == (24, len(names))
    for row, point in zip(batch, points):
        result = vehicle.evaluate(dict(zip(KEYS, point)))
        expected = [result.metrics.get(name, float("nan")) for name in names]
        np.testing.assert_array_equal(row, expected)


def test_a_batch_does_not_depend_on_the_thread_count(vehicle):
    points = designs(16, seed=3)
    one = vehicle.evaluate_batch(points, keys=KEYS, threads=1)
    two = vehicle.evaluate_batch(points, keys=KEYS, threads=2)
    np.testing.assert_array_equal(one, two)


def test_failed_rows_are_nan_with_a_status(vehicle):
    points = np.array([[9000.0, 100.0], [9000.0, -5.0]])  # a speed must be > 0
    values, statuses, reasons = vehicle.evaluate_batch(
        points, keys=["control.cv", "operation.speed_mph"], metrics=["rms_front_accel_g"],
        return_status=True)
    assert statuses == ["ok", "infeasible-design"]
    assert np.isfinite(values[0, 0]) and np.isnan(values[1, 0])
    assert "operation.speed_mph" in reasons[1] and reasons[0] == ""


def test_bad_keys_and_shapes_raise_before_evaluating(vehicle):
    with pytest.raises(railopt.UserError, match="control.nope"):
        vehicle.evaluate_batch(designs(2), keys=["control.cv", "control.nope"])
    with pytest.raises(railopt.UserError, match="control.law"):
        vehicle.evaluate_batch(designs(2), keys=["control.cv", "control.law"])
    with pytest.raises(railopt.UserError, match="no_such_metric"):
        vehicle.evaluate_batch(designs(2), keys=KEYS, metrics=["no_such_metric"])
    with pytest.raises(railopt.UserError, match="2-D"):
        vehicle.evaluate_batch(np.zeros(4), keys=KEYS)


def test_the_gil_is_released_during_a_batch(vehicle):
    # A Python thread counts while the batch runs. With the GIL held for the
    # whole batch it could not count at all between the two reads below.
    counter = [0]
    stop = threading.Event()

    def count():
        while not stop.is_set():
            counter[0] += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.05)
        points = designs(400, seed=11)
        before = counter[0]
        start = time.perf_counter()
        vehicle.evaluate_batch(points, keys=KEYS, threads=1)
        elapsed = time.perf_counter() - start
        during = counter[0] - before
    finally:
        stop.set()
        thread.join()
    assert elapsed > 0.05, "the batch must last long enough to see the other thread"
    assert during > 1000, f"the Python thread counted {during} times in a {elapsed:.2f} s batch"
