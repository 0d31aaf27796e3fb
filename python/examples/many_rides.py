"""Many rides in parallel (docs/python.md, "Many rides"): each ride is one
independent run, so a study is a plain map over rides. With joblib when it
is installed (Debian: python3-joblib), else the standard library's process
pool. python3 python/examples/many_rides.py RIDE.csv[:RIDE.y4m] ..."""
import sys
import svcvv


def one_ride(spec):
    """'ride.csv' or 'ride.csv:ride.y4m' -> (name, final MSI SVC, SVC-VV) in %."""
    csv, _, y4m = spec.partition(":")
    cam = {}
    if y4m:
        frames, times = svcvv.read_y4m(y4m)
        cam = dict(frames=frames, frame_times=times)
    out = svcvv.run(*svcvv.read_imu(csv), **cam)
    return csv, out["msi_svc"][-1], out["msi_svcvv"][-1]


if __name__ == "__main__":
    rides = sys.argv[1:]
    try:
        from joblib import Parallel, delayed
        results = Parallel(n_jobs=2)(delayed(one_ride)(r) for r in rides)
        how = "joblib"
    except ImportError:
        from concurrent.futures import ProcessPoolExecutor
        with ProcessPoolExecutor(max_workers=2) as pool:
            results = list(pool.map(one_ride, rides))
        how = "concurrent.futures"
    for name, svc, svcvv_ in results:
        print("%s: MSI SVC %.4f %%, SVC-VV %.4f %% (%s)" % (name, svc, svcvv_, how))
