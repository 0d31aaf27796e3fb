"""run(), Model, vvp() and VVP: the model runs of svcvv.h over NumPy arrays.

Units and frames are those of docs/interfaces.md section 1: head frame x
right, y up, z backward; specific force in m/s^2 (upright and still:
(0, +9.81, 0)); angular velocity in rad/s; angles in degrees from +x toward
+y (upright 90); time in s; MSI in %.
"""

from __future__ import annotations

import collections
import ctypes
import numbers
import os
import re
import sys
import tempfile
import threading
import warnings
from typing import TYPE_CHECKING, Any, Dict, List, Mapping, NoReturn, Optional, Tuple, TypeVar

import numpy as np

from . import _lib

if TYPE_CHECKING:
    import pandas  # type: ignore[import]
    from numpy.typing import ArrayLike, NDArray


class SvcvvError(ValueError):
    """A failure reported by libsvcvv (its one-line message), or bad input."""


class SvcvvWarning(UserWarning):
    """A warning of the library (msisim's warnings, e.g. a head that starts
    far from upright), issued through Python's warnings module."""


# Import options of read_imu (keyword spelling); with the run options they
# are the names a library message may start with.
IMPORT_OPTIONS = ("imu_col", "imu_format", "time_unit", "acc_unit", "gyro_unit", "axis_remap")
_NAME = re.compile(r"(?<![\w-])(--)?([a-z][a-z0-9]*(?:-[a-z0-9]+)+|[a-z][a-z0-9]*)(?=[:\s'\",)]|$)")


# library names whose keyword argument is spelled otherwise
_ALIAS = {"imu-format": "format"}


def _py_message(msg: str) -> str:
    """A library message in Python's words: option names as the keyword
    arguments (acc_unit, not acc-unit or --acc-unit)."""
    try:
        known = set(options()) | {k.replace("_", "-") for k in IMPORT_OPTIONS}
    except ImportError:
        known = {k.replace("_", "-") for k in IMPORT_OPTIONS}

    def sub(m: "re.Match[str]") -> str:
        name = m.group(2)
        if name in known and (m.group(1) or "-" in name or m.start() == 0):
            return _ALIAS.get(name, name.replace("-", "_"))
        return m.group(0)
    return _NAME.sub(sub, msg)


# ---- the library's warnings (written to file descriptor 2) into warnings.warn
_cap_lock = threading.RLock()
_cap_fd = -1  # an unlinked temporary file, opened once
_cap_depth = 0
_cap_saved = -1


class _Captured:
    """Around a library call: file descriptor 2 goes to a temporary file;
    afterwards each "svcvv: warning: ..." line becomes a SvcvvWarning and any
    other text is passed on to the real standard error. Calls are serialised
    by a lock while captured (the library's own calls are short, or are one
    whole run)."""

    def __enter__(self) -> "_Captured":
        global _cap_fd, _cap_depth, _cap_saved
        _cap_lock.acquire()
        _cap_depth += 1
        if _cap_depth == 1:
            try:
                if _cap_fd < 0:
                    fd, name = tempfile.mkstemp(prefix="svcvv-stderr-")
                    os.unlink(name)
                    _cap_fd = fd
                if sys.stderr is not None:
                    sys.stderr.flush()
                _cap_saved = os.dup(2)
                os.dup2(_cap_fd, 2)
            except (OSError, ValueError, AttributeError):
                _cap_saved = -1
        return self

    def __exit__(self, *exc: object) -> None:
        global _cap_depth, _cap_saved
        try:
            _cap_depth -= 1
            if _cap_depth == 0 and _cap_saved >= 0:
                os.dup2(_cap_saved, 2)
                os.close(_cap_saved)
                _cap_saved = -1
                fd = _cap_fd
                n = os.lseek(fd, 0, os.SEEK_CUR)
                if n > 0:
                    os.lseek(fd, 0, os.SEEK_SET)
                    text = os.read(fd, n).decode(errors="replace")
                    os.lseek(fd, 0, os.SEEK_SET)
                    os.ftruncate(fd, 0)
                    _forward(text)
        finally:
            _cap_lock.release()


def _forward(text: str) -> None:
    other = []
    for line in text.splitlines(True):
        if line.startswith("svcvv: warning: "):
            warnings.warn(_py_message(line[len("svcvv: warning: "):].rstrip("\n")),
                          SvcvvWarning, stacklevel=4)
        else:
            other.append(line)
    if other:
        sys.stderr.write("".join(other))
        sys.stderr.flush()


# Columns holding integer codes (bit flags), returned as int64 arrays.
INT_COLUMNS = frozenset(("flags", "status", "imu_flags"))

# Options whose value is on|off (the others take 0|1 for a bool).
_BOOL_WORDS = {"gravity-check": ("off", "on")}

# feed() passes a frame this much before its step (s): more than the library's
# 1 us time rounding, far less than a 10 ms step
_EARLY = 2e-6

_columns = None
_xcolumns = None
_options = None
_Row = None
_RowX = None


def columns() -> Tuple[str, ...]:
    """The output column names, in msisim's --out order (svcvv_column)."""
    global _columns
    if _columns is None:
        L = _lib.lib()
        _columns = tuple(L.svcvv_column(i).decode() for i in range(_lib.NCOLS))
    return _columns


def vp3d_columns() -> Tuple[str, ...]:
    """The columns a vvp_method="vp3d" run has after columns() (svcvv_xcolumn):
    theta_vv_pitch deg (+ camera looking down), theta_g_pitch deg (the
    head's pitch, the same convention), vv_conf 0..1; msisim --vvp-method
    vp3d's last three."""
    global _xcolumns
    if _xcolumns is None:
        L = _lib.lib()
        _xcolumns = tuple(L.svcvv_xcolumn(i).decode() for i in range(_lib.NXCOLS))
    return _xcolumns


def options() -> Tuple[str, ...]:
    """The option names svcvv_set takes, in the C spelling ('hill-n'); as
    keyword arguments they are written with '_' (hill_n=2)."""
    global _options
    if _options is None:
        L = _lib.lib()
        names: List[str] = []
        while True:
            s = L.svcvv_option(len(names))
            if s is None:
                break
            names.append(s.decode())
        _options = tuple(names)
    return _options


def _row_type(vp3d: bool = False) -> Any:
    global _Row, _RowX
    if vp3d:
        if _RowX is None:
            _RowX = collections.namedtuple("Row", columns() + vp3d_columns())  # type: ignore[misc]
        return _RowX
    if _Row is None:
        _Row = collections.namedtuple("Row", columns())  # type: ignore[misc]
    return _Row


def _option_string(name: str, value: object) -> str:
    """The string svcvv_set gets for a Python option value."""
    if isinstance(value, (bool, np.bool_)):
        off, on = _BOOL_WORDS.get(name, ("0", "1"))
        return on if value else off
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))  # round-trips: strtod gives the same double
    if isinstance(value, str):
        if "\0" in value:
            raise ValueError("option %s: value contains a NUL character" % name)
        return value
    if name == "camera-intrinsics" and isinstance(value, (tuple, list, np.ndarray)):
        # camera_intrinsics=(fx, fy, cx, cy): the library's "fx,fy,cx,cy"
        vals = list(value)
        if not all(isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))
                   for v in vals):
            raise TypeError("option %s: a sequence of numbers is needed"
                            % name.replace("-", "_"))
        return ",".join(repr(float(v)) for v in vals)
    raise TypeError("option %s: a %s is not a number, a bool or a string"
                    % (name.replace("-", "_"), type(value).__name__))


def _check_options(opts: Mapping[str, object]) -> List[Tuple[str, str]]:
    """{'hill_n': 2, ...} -> [('hill-n', '2'), ...]; unknown names raise."""
    valid = options()
    out = []
    for key, value in opts.items():
        name = key.replace("_", "-")
        if name not in valid:
            raise TypeError("unknown option %r; the options are: %s"
                            % (key, ", ".join(v.replace("-", "_") for v in valid)))
        if value is None:  # the default
            continue
        out.append((name, _option_string(name, value)))
    return out


class _Run:
    """One svcvv_t, freed by close() (or when garbage collected)."""

    def __init__(self, opts: Mapping[str, object]) -> None:
        self._L = _lib.lib()
        self._s = None
        settings = _check_options(opts)  # before allocating anything
        s = self._L.svcvv_new()
        if not s:
            raise MemoryError("svcvv: out of memory creating a run")
        self._s = s
        try:
            for name, value in settings:
                self._call("svcvv_set", name.encode(), value.encode())  # names the option
        except BaseException:
            self.close()
            raise

    def _error(self) -> str:
        msg = self._L.svcvv_error(self._s)
        return msg.decode(errors="replace") if msg else "failed"

    def _call(self, fn: str, *args: Any, what: Optional[str] = None) -> int:
        if self._s is None:
            raise ValueError("the run is closed")
        with _Captured():
            rc = getattr(self._L, fn)(self._s, *args)
        if rc < 0:
            msg = _py_message(self._error())
            raise SvcvvError("%s: %s" % (what, msg) if what else msg)
        return rc

    def close(self) -> None:
        if self._s is not None:
            self._L.svcvv_free(self._s)
            self._s = None

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

    def nx(self) -> int:
        """The vp3d columns of this run (svcvv_xcolumns): NXCOLS or 0."""
        return int(self._L.svcvv_xcolumns(self._s))

    def rows(self) -> NDArray[np.float64]:
        """n x (NCOLS + nx()): the columns, then the vp3d columns."""
        nx = self.nx()
        n = self._L.svcvv_nrows(self._s)
        if n == 0:
            return np.empty((0, _lib.NCOLS + nx))
        p = self._L.svcvv_rows(self._s)
        buf = (ctypes.c_double * (n * _lib.NCOLS)).from_address(p)
        rows = np.frombuffer(buf, dtype=np.float64).reshape(n, _lib.NCOLS)
        if nx == 0:
            return rows.copy()
        px = self._L.svcvv_xrows(self._s)
        xbuf = (ctypes.c_double * (n * nx)).from_address(px)
        return np.hstack((rows, np.frombuffer(xbuf, dtype=np.float64).reshape(n, nx)))


def _real_array(x: ArrayLike, name: str) -> NDArray[np.float64]:
    a = np.asarray(x)
    if a.dtype.kind not in "fiu":
        raise TypeError("%s: need real numbers, got an array of dtype %s" % (name, a.dtype))
    return np.ascontiguousarray(a, dtype=np.float64)


def _imu_arrays(t: ArrayLike, acc: ArrayLike, gyro: ArrayLike) -> List[NDArray[np.float64]]:
    t = _real_array(t, "t")
    if t.ndim != 1:
        raise ValueError("t: need a 1-D array (n,) of times in s, got shape %s" % (t.shape,))
    n = t.shape[0]
    out = [t]
    for a, name, unit in ((acc, "acc", "m/s^2"), (gyro, "gyro", "rad/s")):
        a = _real_array(a, name)
        if a.shape != (n, 3):
            raise ValueError("%s: need shape (n, 3) = (%d, 3) (%s, head frame; n = len(t)), "
                             "got %s" % (name, n, unit, a.shape))
        out.append(a)
    return out


def _times(t: ArrayLike, name: str, n: Optional[int] = None) -> NDArray[np.float64]:
    t = _real_array(t, name)
    if t.ndim == 0:
        t = t.reshape(1)
    if t.ndim != 1:
        raise ValueError("%s: need a number or a 1-D array, got shape %s" % (name, t.shape))
    if n is not None and t.shape[0] != n:
        raise ValueError("%s: %d times for %d values" % (name, t.shape[0], n))
    return t


def _frame2d(frame: ArrayLike, name: str = "frame") -> NDArray[np.uint8]:
    """A 2-D uint8 luma image, rows of positive stride and unit pixel step."""
    f = np.asarray(frame)
    if f.dtype != np.uint8:
        raise TypeError("%s: need 8-bit luma (dtype uint8), got dtype %s" % (name, f.dtype))
    if f.ndim != 2:
        raise ValueError("%s: need a 2-D array (height, width), got shape %s" % (name, f.shape))
    if f.strides[1] != 1 or f.strides[0] < f.shape[1]:
        f = np.ascontiguousarray(f)
    return f


def _frames3d(frames: ArrayLike, frame_times: Optional[ArrayLike]) -> Tuple[NDArray[np.uint8], NDArray[np.float64]]:
    f = np.asarray(frames)
    if f.dtype != np.uint8:
        raise TypeError("frames: need 8-bit luma (dtype uint8), got dtype %s" % f.dtype)
    if f.ndim != 3:
        raise ValueError("frames: need a 3-D array (n, height, width), got shape %s" % (f.shape,))
    f = np.ascontiguousarray(f)
    if frame_times is None:
        raise TypeError("frames need frame_times (s, the IMU's clock; read_y4m returns them)")
    return f, _times(frame_times, "frame_times", f.shape[0])


def _result(rows: NDArray[np.float64], dataframe: bool) -> Any:
    out = {}
    names = columns() + (vp3d_columns() if rows.shape[1] > _lib.NCOLS else ())
    for i, name in enumerate(names):
        col = rows[:, i].copy()
        out[name] = col.astype(np.int64) if name in INT_COLUMNS else col
    if dataframe:
        return to_dataframe(out)
    return out


def to_dataframe(result: Mapping[str, NDArray[Any]]) -> "pandas.DataFrame":
    """A dict of columns (run(), Model.feed()) as a pandas DataFrame."""
    try:
        import pandas
    except ImportError:
        raise ImportError("svcvv: dataframe=True needs pandas (Debian: python3-pandas)") from None
    names = columns() + tuple(k for k in vp3d_columns() if k in result)
    return pandas.DataFrame({k: result[k] for k in names})


def run(t: ArrayLike, acc: ArrayLike, gyro: ArrayLike, theta_vv: Optional[ArrayLike] = None,
        theta_vv_t: Optional[ArrayLike] = None, frames: Optional[ArrayLike] = None,
        frame_times: Optional[ArrayLike] = None, dataframe: bool = False,
        **options: Any) -> Any:
    """Run both models over a recording, as `msisim --out` does.

    t (n,) s, strictly increasing; acc (n, 3) specific force m/s^2; gyro
    (n, 3) rad/s; head frame, at any rate 20..2000 Hz (put onto the 10 ms
    grid unless resample="off"). The camera: frames (m, height, width) uint8
    luma taken at frame_times (m,) s, or visual verticals theta_vv (k,) deg
    at theta_vv_t (k,) s; neither: no camera (msi_svcvv NaN unless
    no_camera_vv="upright"). options: msisim's options with '_' for '-'
    (engine="double", hill_n=1, cf_gain=0.02, decimate=1, ...);
    vvp_method="vp3d" (the 3D visual vertical, with frames; engine fixed)
    with camera_intrinsics=(fx, fy, cx, cy) in pixels of the full frame
    and vp3d_decimate="auto" (vp3d's own k) or 1..8.

    Returns a dict of arrays keyed by column name (columns(), and with
    vvp_method="vp3d" vp3d_columns() too), one row per model step; a pandas
    DataFrame with dataframe=True.
    """
    ta, fa, wa = _imu_arrays(t, acc, gyro)
    frames_a: Optional[NDArray[np.uint8]] = None
    ft_a: Optional[NDArray[np.float64]] = None
    tv_a: Optional[NDArray[np.float64]] = None
    tvt_a: Optional[NDArray[np.float64]] = None
    if frames is not None and theta_vv is not None:
        raise ValueError("give frames or theta_vv, not both")
    if frames is None and frame_times is not None:
        raise TypeError("frame_times without frames")
    if theta_vv is None and theta_vv_t is not None:
        raise TypeError("theta_vv_t without theta_vv")
    if frames is not None:
        frames_a, ft_a = _frames3d(frames, frame_times)
    if theta_vv is not None:
        tv_a = _times(theta_vv, "theta_vv")
        if theta_vv_t is None:
            raise TypeError("theta_vv needs theta_vv_t (s, the IMU's clock)")
        tvt_a = _times(theta_vv_t, "theta_vv_t", tv_a.shape[0])
    r = _Run(options)
    try:
        r._call("svcvv_imu", ta.shape[0], ta.ctypes.data, fa.ctypes.data, wa.ctypes.data)
        if frames_a is not None and ft_a is not None:
            n, h, w = frames_a.shape
            # not copied by the library: frames stays referenced here until
            # svcvv_run() has returned
            r._call("svcvv_frames", n, ft_a.ctypes.data, frames_a.ctypes.data, w, h)
        if tv_a is not None and tvt_a is not None:
            r._call("svcvv_theta_vv", tv_a.shape[0], tvt_a.ctypes.data, tv_a.ctypes.data)
        r._call("svcvv_run")
        rows = r.rows()
    finally:
        r.close()
    return _result(rows, dataframe)


_O = TypeVar("_O", bound="_Owner")


class _Owner:
    """Owns one library run: close() frees it, as does leaving a with block."""

    def __init__(self, options: Mapping[str, object]) -> None:
        self._r = _Run(options)

    def close(self) -> None:
        """Free the run (also on leaving a with block)."""
        self._r.close()

    def __enter__(self: _O) -> _O:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class Model(_Owner):
    """A streaming run (live use): one model step (10 ms) per IMU sample.

    with svcvv.Model(engine="fixed") as m:
        m.frame(t_cam, luma)           # a camera frame (or m.theta_vv(t, deg))
        row = m.step(t, f, w)          # one sample -> one output row
        rows = m.feed(t, acc, gyro)    # many samples -> dict of arrays

    A frame or visual vertical is used from the first step whose time is at
    or after its own. Rows are not kept by the library: memory stays flat.
    After a failed step the run is over: every later step(), feed(),
    frame() or theta_vv() raises SvcvvError with the failure's message
    until reset() starts a new run with the same options.
    """

    def __init__(self, **options: Any) -> None:
        super().__init__(options)
        self._options = dict(options)
        self._failed: Optional[str] = None  # the message of the failed step
        self._row = np.empty(_lib.NCOLS)
        self._xrow = np.empty(_lib.NXCOLS)

    def reset(self) -> None:
        """Start again: a new run with the same options (the model's state,
        camera input and a failure are forgotten)."""
        self._r.close()
        self._r = _Run(self._options)
        self._failed = None

    def _check(self) -> None:
        if self._failed is not None:
            raise SvcvvError("the run ended at a failed step (%s); reset() starts a new one"
                             % self._failed)

    def _fail(self, msg: str) -> NoReturn:
        self._failed = msg
        raise SvcvvError(msg)

    def step(self, t: float, f: ArrayLike, w: ArrayLike) -> Any:
        """One IMU sample (t s, f (3,) m/s^2, w (3,) rad/s) -> a Row (a
        namedtuple of the columns; row._asdict() for a dict)."""
        f = _real_array(f, "f")
        w = _real_array(w, "w")
        if f.shape != (3,) or w.shape != (3,):
            raise ValueError("step: f and w need shape (3,), got %s and %s" % (f.shape, w.shape))
        if not isinstance(t, numbers.Real):
            raise TypeError("step: t must be a number (s), got %s" % type(t).__name__)
        self._check()
        try:
            self._r._call("svcvv_step_x", float(t), f.ctypes.data, w.ctypes.data,
                          self._row.ctypes.data, self._xrow.ctypes.data,
                          what="step at t = %r" % t)
        except SvcvvError as e:
            self._fail(str(e))
        vals = [int(v) if c in INT_COLUMNS else float(v) for c, v in zip(columns(), self._row)]
        vp3d = self._r.nx() > 0
        if vp3d:
            vals += [float(v) for v in self._xrow]
        return _row_type(vp3d)(*vals)

    def feed(self, t: ArrayLike, acc: ArrayLike, gyro: ArrayLike,
             frames: Optional[ArrayLike] = None, frame_times: Optional[ArrayLike] = None,
             theta_vv: Optional[ArrayLike] = None, theta_vv_t: Optional[ArrayLike] = None,
             dataframe: bool = False) -> Any:
        """Many IMU samples -> a dict of arrays (one row per sample), as
        step() would give one by one. Camera frames (or visual verticals)
        given here are handed to the library a little before the first step
        at or after their time (the library holds them until then, comparing
        times on its 1 us clock), so feed() of a whole recording equals
        run(..., resample="off")."""
        ta, acc_a, gyro_a = _imu_arrays(t, acc, gyro)
        self._check()
        n = ta.shape[0]
        cam: List[Tuple[float, int, Any]] = []  # (time, kind, value) in time order
        frames_a: Any = None
        if frames is not None:
            frames_a, ft_a = _frames3d(frames, frame_times)
            cam = [(ft_a[i], 0, i) for i in range(frames_a.shape[0])]
        elif frame_times is not None:
            raise TypeError("frame_times without frames")
        if theta_vv is not None:
            if frames is not None:
                raise ValueError("give frames or theta_vv, not both")
            tv_a = _times(theta_vv, "theta_vv")
            if theta_vv_t is None:
                raise TypeError("theta_vv needs theta_vv_t (s, the IMU's clock)")
            tvt_a = _times(theta_vv_t, "theta_vv_t", tv_a.shape[0])
            cam = [(tvt_a[i], 1, tv_a[i]) for i in range(tv_a.shape[0])]
        L, s = self._r._L, self._r._s
        if s is None:
            raise ValueError("the run is closed")
        nx = self._r.nx()
        rows = np.empty((n, _lib.NCOLS))
        xrows = np.empty((n, max(nx, 1)))
        step = L.svcvv_step_x
        fa, wa, ra, xa = acc_a.ctypes.data, gyro_a.ctypes.data, rows.ctypes.data, xrows.ctypes.data
        tl = ta.tolist()
        k = 0
        with _Captured():
            for i in range(n):
                while k < len(cam) and cam[k][0] <= tl[i] + _EARLY:
                    if cam[k][1] == 0:
                        self.frame(cam[k][0], frames_a[cam[k][2]])
                    else:
                        self.theta_vv(cam[k][0], cam[k][2])
                    k += 1
                if step(s, tl[i], fa + 24 * i, wa + 24 * i, ra + 8 * _lib.NCOLS * i,
                        xa + 8 * nx * i if nx else None) < 0:
                    self._fail("step %d (t = %r): %s" % (i, tl[i], _py_message(self._r._error())))
        return _result(np.hstack((rows, xrows)) if nx else rows, dataframe)

    def frame(self, t: float, frame: ArrayLike) -> None:
        """A camera frame: 2-D uint8 luma (row 0 the top), taken at t (s).
        Copied by the library."""
        f = _frame2d(frame)
        h, w = f.shape
        self._check()
        self._r._call("svcvv_frame", float(t), f.ctypes.data, w, h, f.strides[0],
                      what="frame at t = %r" % t)

    def theta_vv(self, t: ArrayLike, theta: ArrayLike) -> None:
        """Visual verticals measured elsewhere: theta (deg) at times t (s),
        scalars or 1-D arrays."""
        theta = _times(theta, "theta")
        t = _times(t, "t", theta.shape[0])
        self._check()
        self._r._call("svcvv_theta_vv", theta.shape[0], t.ctypes.data, theta.ctypes.data)


def _vvp_result(out: NDArray[np.float64]) -> Dict[str, Any]:
    return {"theta": float(out[0]), "theta_raw": float(out[1]), "no_edges": bool(out[2]),
            "bins": out[3:6].copy(), "weights": out[6:9].copy()}


def _vp3d_result(out: NDArray[np.float64]) -> Dict[str, Any]:
    return {"theta": float(out[0]), "pitch": float(out[1]), "conf": float(out[2]),
            "no_est": bool(out[3]), "theta_raw": float(out[4]), "pitch_raw": float(out[5]),
            "conf_raw": float(out[6]), "u": out[7:10].copy(), "edges": int(out[10]),
            "inliers": int(out[11]), "flags": int(out[12])}


class VVP(_Owner):
    """The visual-vertical predictor alone over a sequence of frames (one
    video: it smooths over frames). Options: engine, decimate, vvp_border,
    vvp_kernel, vvp_bins (the others are accepted and have no effect).

    VVP(vvp_method="vp3d") is the 3D one (svcvv_vp3d; engine fixed, with
    camera_intrinsics): frame() then returns dict(theta deg (smoothed roll,
    90 upright), pitch deg (+ camera looking down), conf 0..1, no_est bool
    (no estimate from this frame: the smoothed values held), theta_raw,
    pitch_raw, conf_raw (this frame alone), u (3,) (the smoothed up-vector,
    camera frame x right, y down, z forward), edges, inliers, flags), the
    values a model run with vvp_method="vp3d" holds from that frame."""

    def __init__(self, **options: Any) -> None:
        super().__init__(options)
        self._vp3d = options.get("vvp_method") == "vp3d"
        self._out = np.empty(_lib.VP3D_NOUT if self._vp3d else _lib.VVP_NOUT)

    def frame(self, frame: ArrayLike) -> Dict[str, Any]:
        """One 2-D uint8 luma frame -> dict(theta deg (smoothed), theta_raw
        deg, no_edges bool, bins (3,) deg (the top-3 bin labels), weights (3,)
        (sum 1))."""
        f = _frame2d(frame)
        h, w = f.shape
        if self._vp3d:
            self._r._call("svcvv_vp3d", f.ctypes.data, w, h, f.strides[0], self._out.ctypes.data,
                          what="vp3d")
            return _vp3d_result(self._out)
        self._r._call("svcvv_vvp", f.ctypes.data, w, h, f.strides[0], self._out.ctypes.data,
                      what="vvp")
        return _vvp_result(self._out)

    __call__ = frame

    def frames(self, frames: ArrayLike) -> Dict[str, Any]:
        """(n, height, width) uint8 -> dict of arrays: theta (n,), theta_raw
        (n,), no_edges (n,) bool, bins (n, 3), weights (n, 3)."""
        f = np.asarray(frames)
        if f.ndim != 3:
            raise ValueError("frames: need a 3-D array (n, height, width), got shape %s"
                             % (f.shape,))
        n = f.shape[0]
        if self._vp3d:  # the same keys as frame(), as arrays
            out = {"theta": np.empty(n), "pitch": np.empty(n), "conf": np.empty(n),
                   "no_est": np.empty(n, bool), "theta_raw": np.empty(n),
                   "pitch_raw": np.empty(n), "conf_raw": np.empty(n), "u": np.empty((n, 3)),
                   "edges": np.empty(n, np.int64), "inliers": np.empty(n, np.int64),
                   "flags": np.empty(n, np.int64)}
        else:
            out = {"theta": np.empty(n), "theta_raw": np.empty(n), "no_edges": np.empty(n, bool),
                   "bins": np.empty((n, 3)), "weights": np.empty((n, 3))}
        for i in range(n):
            r = self.frame(f[i])
            for k, v in r.items():
                out[k][i] = v
        return out


def vvp(frame: ArrayLike, decimate: int = 2, engine: str = "fixed", **options: Any) -> Dict[str, Any]:
    """The visual vertical of one frame (a fresh predictor: no smoothing
    history) -> dict(theta, theta_raw, no_edges, bins, weights), or with
    vvp_method="vp3d" VVP's vp3d dict (theta, pitch, conf, ...); VVP for a
    video."""
    with VVP(decimate=decimate, engine=engine, **options) as p:
        return p.frame(frame)
