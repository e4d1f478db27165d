"""Objects are immutable and picklable; long calls release the GIL; a thread bound applies."""

import pickle
import threading

import numpy as np
import pytest

import ahv


def test_every_object_round_trips_through_pickle(vehicle, model, design, linear):
    v = pickle.loads(pickle.dumps(vehicle))
    assert v == vehicle and v.fingerprint() == vehicle.fingerprint()
    m = pickle.loads(pickle.dumps(model))
    assert repr(m) == repr(model) and m.states == model.states
    t = pickle.loads(pickle.dumps(design))
    assert t.to_dict() == design.to_dict()
    np.testing.assert_array_equal(t.x, design.x)
    lin = pickle.loads(pickle.dumps(linear))
    np.testing.assert_array_equal(lin.A, linear.A)


def test_a_model_with_other_physics_pickles_with_them(vehicle):
    m = vehicle.model(modes=2, viscous=False, structure_temperature=500.0)
    back = pickle.loads(pickle.dumps(m))
    assert back.modes == 2 and "viscous=False" in repr(back) and "500" in repr(back)


def test_objects_are_immutable(design, vehicle):
    with pytest.raises(AttributeError):
        design.alpha = 0.0
    # Arrays are copies: writing one leaves the object as it was.
    x = design.x
    x[0] = 1.0
    assert design.x[0] != 1.0
    assert hash(vehicle) == hash(ahv.Vehicle.default()) and vehicle in {ahv.Vehicle.default()}


def test_a_long_call_releases_the_gil(vehicle):
    # While one thread runs a trim map in Rust, this thread keeps running Python: with
    # the GIL held it could not take a single step until the call returned.
    done = threading.Event()
    steps = 0

    def work():
        vehicle.trim_map([7.0, 8.0, 9.0], [24_000.0, 27_000.0], viscous=False)
        done.set()

    worker = threading.Thread(target=work)
    worker.start()
    while not done.is_set():
        steps += 1
    worker.join()
    assert steps > 10_000, steps


def test_two_threads_trim_concurrently_and_agree(model):
    results = {}

    def work(key, mach):
        results[key] = model.trim(mach, 25_000.0).to_dict()

    threads = [threading.Thread(target=work, args=(k, m)) for k, m in [("a", 8.0), ("b", 8.0), ("c", 7.5)]]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results["a"] == results["b"]
    assert results["c"]["mach"] == 7.5


def test_results_do_not_depend_on_the_thread_count(vehicle):
    alpha = np.radians(np.linspace(-2, 8, 41))
    before = ahv.get_num_threads()
    try:
        ahv.set_num_threads(1)
        assert ahv.get_num_threads() == 1
        one = vehicle.aero(8.0, alpha, viscous=True)
        ahv.set_num_threads(2)
        two = vehicle.aero(8.0, alpha, viscous=True)
    finally:
        ahv.set_num_threads(0)
    for k in one:
        np.testing.assert_array_equal(one[k], two[k])
    assert ahv.get_num_threads() == before
    with pytest.raises(ValueError):
        ahv.set_num_threads(100_000)
