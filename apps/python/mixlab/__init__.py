"""mixlab: a virtual testing lab for asphalt mixtures, from Python.

The functions run the same code as the ``mixlab`` program and return the documents its ``--json``
prints, as dicts and lists, with numeric lists as numpy arrays:

* a list of numbers becomes a 1-D array (``None``, JSON's stand-in for NaN, becomes ``nan``);
* a list of equally long lists of numbers becomes a 2-D array;
* a list of records (dicts) whose values are all numbers becomes a numpy structured array, so
  ``doc["curve"]["probability"]`` is an array and ``doc["curve"][0]`` one record.

Keyword options are the command's own options, ``_`` for ``-``: ``fit(x, rank_by="bic")`` is
``mixlab fit --rank-by bic``; ``True`` gives a flag, ``False`` or ``None`` leaves it out, a list
gives a comma list. Errors: ``ValueError`` for bad input (the CLI's exit 2), ``RuntimeError`` for a
failed computation (exit 1), with the CLI's one-line message. See docs/python.md.

Without numpy (Debian: python3-numpy) the module still imports and the documents keep their plain
lists; tables read from files become dicts of column lists.
"""

import math
import numbers
import os
import tempfile

try:
    import numpy as np
except ImportError:  # an interpreter without numpy: plain lists (see the docstring)
    np = None

from . import _mixlab

__version__ = _mixlab.__version__
__all__ = ["fit", "forcefit", "crush", "specimen", "lab", "presets", "resolve_materials", "data_dir"]


# ---- documents to numpy ------------------------------------------------------------------

def _is_number(v):
    return v is None or (isinstance(v, numbers.Real) and not isinstance(v, bool))


def _number_array(values):
    if all(isinstance(v, numbers.Integral) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=np.int64)
    return np.array([math.nan if v is None else float(v) for v in values], dtype=float)


def _records(rows):
    keys = list(rows[0].keys())
    fields = []
    for k in keys:
        column = [r[k] for r in rows]
        if all(isinstance(v, numbers.Integral) and not isinstance(v, bool) for v in column):
            fields.append((k, np.int64))
        elif all(isinstance(v, bool) for v in column):
            fields.append((k, np.bool_))
        else:
            fields.append((k, float))
    out = np.empty(len(rows), dtype=fields)
    for k, _ in fields:
        out[k] = [math.nan if r[k] is None else r[k] for r in rows]
    return out


def _arrays(doc):
    """Numeric lists of a document as numpy arrays (see the module's docstring)."""
    if np is None:
        return doc
    if isinstance(doc, dict):
        return {k: _arrays(v) for k, v in doc.items()}
    if not isinstance(doc, list) or not doc:
        return doc
    if all(_is_number(v) for v in doc) and any(v is not None for v in doc):
        return _number_array(doc)
    if all(isinstance(v, list) and v and all(_is_number(x) for x in v) for v in doc) and \
            len({len(v) for v in doc}) == 1:
        return np.array([[math.nan if x is None else x for x in v] for v in doc], dtype=float)
    if all(isinstance(v, dict) and v for v in doc):
        keys = list(doc[0].keys())
        if all(list(v.keys()) == keys for v in doc) and \
                all(_is_number(x) or isinstance(x, bool) for v in doc for x in v.values()):
            return _records(doc)
    return [_arrays(v) for v in doc]


def _table(path):
    """A CSV file the CLI wrote, as a pandas DataFrame when pandas is installed, else a numpy
    structured array (one field per column)."""
    try:
        import pandas
        return pandas.read_csv(path)
    except ImportError:
        pass
    if np is not None:
        return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    import csv
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return {name: [row[k] for row in rows[1:]] for k, name in enumerate(rows[0])}


# ---- keyword arguments to the command's options ----------------------------------------

def _text(v):
    if isinstance(v, bool):
        raise ValueError(f"{v!r} is not a value here")
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        return repr(float(v))  # repr round-trips: the CLI parses the same double
    return str(v)


def _flat(values, what):
    """A 1-D sequence of numbers as a list of floats."""
    if np is not None:
        x = np.asarray(values, dtype=float)
        if x.ndim != 1:
            raise ValueError(f"{what}: expected a 1-D sequence, got shape {x.shape}")
        return x.tolist()
    return [float(v) for v in values]


def _list_text(v):
    if isinstance(v, (list, tuple)) or (np is not None and isinstance(v, np.ndarray)):
        return ",".join(_text(x) for x in _flat(v, "a list option"))
    return _text(v)


def _args(options, refused=()):
    args = []
    for key, value in options.items():
        if key in refused:
            raise ValueError(f"{key}: not an option here (the Python function takes care of it)")
        flag = "--" + key.replace("_", "-")
        if value is None or value is False:
            continue
        if value is True:
            args.append(flag)
        else:
            args += [flag, _list_text(value)]
    return args


def _key_values(mapping, what):
    if isinstance(mapping, str):
        return mapping
    if not isinstance(mapping, dict):
        raise ValueError(f"{what}: expected a dict (or the CLI's text), got {type(mapping).__name__}")
    return ",".join(f"{k}={_text(v)}" for k, v in mapping.items())


# ---- the commands ------------------------------------------------------------------------

def fit(values, dist=None, method="mle", binning="equiprobable", *, column="values", **options):
    """Fit distributions to a sample and rank them: the ``mixlab fit --json`` document.

    values:  a 1-D sequence of numbers (a lab column).
    dist:    a family name or a list of them (default: every family that applies); the names
             are those ``mixlab fit --help`` lists under --dist (stats' family table).
    method:  "mle" or "moments";  binning: "equiprobable" or "r" (fitdistrplus' gofstat cells).
    column:  the name the document gives the sample.
    options: bins, alpha, rank_by ("aic", "bic", "chi2", "ks", "ad"), bootstrap, gof_bootstrap,
             seed, as ``mixlab fit``'s options.

    Returns {"n", "column", "fits": [...], "skipped", "ranking", "ranked_by", ...}; each fit has
    its "parameters" (by name), log-likelihood, AIC/BIC and goodness-of-fit statistics.
    """
    x = _flat(values, "values")
    args = ["values", "--column", str(column), "--method", method, "--binning", binning]
    if dist is not None:
        args += ["--dist", dist if isinstance(dist, str) else ",".join(dist)]
    args += _args(options, refused=("out", "json", "group", "skip_missing", "cells", "file"))
    return _arrays(_mixlab.fit(x, args))


def forcefit(forces, method="nls", *, stages=None, **options):
    """Fit the force PDF g(f) = (f+a)^b exp(-c f - d) to maximum contact forces (N): the
    ``mixlab forcefit --json`` document.

    forces:  1-D sequence of forces; stages: one load-stage label a force (each force is divided
             by its stage's mean), or None for one stage.
    method:  "nls" (least squares on the histogram, the seed's) or "mle" (raw forces).
    options: bins, fit_quantile.

    Returns {"force_pdf": {"a", "b", "c", "d", "std_errors", "covariance": {"matrix": 4x4 array}},
    "r_squared", "bins": structured array (centre, count, density, fitted), ...}.
    """
    f = _flat(forces, "forces")
    labels = [] if stages is None else [str(s) for s in stages]
    args = ["forces", "--column", "forces", "--method", method]
    args += _args(options, refused=("out", "json", "stage_column", "column", "file"))
    return _arrays(_mixlab.forcefit(f, labels, args))


def crush(force_pdf, strength, strength_range=None, fbar=None, **options):
    """Crushing probability P(Fbar) of aggregate bonds (seed eq. 5.8): the ``mixlab crush --json``
    document.

    force_pdf:      dict(a=..., b=..., c=..., d=...), the force PDF g (e.g. seed Table 5.2).
    strength:       dict(distribution="normal", mean=149, sd=60): the bond strength PDF h in N;
                    the parameter names are those of ``fit``'s documents (distribution defaults to
                    normal).
    strength_range: (min, max) in N (default: h's support above 0).
    fbar:           mean maximum contact forces (N), a sequence (default: 200 points up to the top
                    of the range).
    options:        normalize_force_pdf, renormalize_strength, tol, check_nested, levels,
                    contacts_per_grain, covariance, strength_se, draws, seed.

    Returns {"force_pdf", "strength", "curve": structured array (fbar, probability,
    error_estimate, ...), "limit_probability", "breakage_limits", ...}.
    """
    args = ["--force-pdf", _key_values(force_pdf, "force_pdf")]
    if isinstance(strength, dict):
        params = dict(strength)
        family = params.pop("distribution", "normal")
        args += ["--strength", f"{family}:{_key_values(params, 'strength')}"]
    else:
        args += ["--strength", str(strength)]
    if strength_range is not None:
        lo, hi = strength_range
        args += ["--strength-range", f"{_text(lo)},{_text(hi)}"]
    if fbar is not None:
        args += ["--fbar", _list_text(fbar)]
    args += _args(options, refused=("out", "json", "cases"))
    return _arrays(_mixlab.crush(args))


def _out_folder(out, prefix):
    return str(out) if out is not None else tempfile.mkdtemp(prefix=prefix)


def specimen(*, out=None, **options):
    """Build a DEM specimen from a gradation (synthetic) or an image: the ``mixlab specimen --json``
    document (specimen.json), with "out", the folder its files went to.

    options: gradation (CSV path; shipped ones under data_dir()/gradations), image, pixel_mm
             (required), geometry, area_fraction, void_fraction, seed, threshold, ... as
             ``mixlab specimen``'s options.
    out:     output folder (default: a new temporary folder).
    The GIL is released while it runs.
    """
    folder = _out_folder(out, "mixlab-specimen-")
    args = ["--out", folder] + _args(options, refused=("json",))
    doc = _arrays(_mixlab.specimen(args))
    doc["out"] = folder
    return doc


def lab(test, specimen, materials, *, out=None, progress=False, **options):
    """Run a virtual lab test: the ``mixlab lab TEST --json`` document (result.json), plus the
    force-displacement curve and each load stage's contact table read from the files it wrote.

    test:      "idt", "brazilian" or "ucs".
    specimen:  as --specimen: "uniform:pixel_mm=2", "synthetic:gradation=FILE,pixel_mm=1,seed=7",
               "lattice:nx=N,ny=N,pixel_mm=P", "image:FILE,pixel_mm=P".
    materials: a preset name (``presets()``; resolved at the specimen's pixel size) or a TOML file.
    out:       output folder (default: a new temporary folder); progress: the progress bar on
               stderr.
    options:   velocity_mm_s, max_steps, stop_fraction, thickness_mm, threads, no_stages, no_vtk,
               hold_check, rate_study, ... as ``mixlab lab``'s options.

    Returns the result document with "out", "force_displacement" (a pandas DataFrame when pandas
    is installed, else a numpy structured array: the CSV's columns) and, for each entry of
    "stages", "contacts_table" (the stage's contacts CSV, likewise). The GIL is released while
    the test runs (other Python threads go on).
    """
    folder = _out_folder(out, f"mixlab-lab-{test}-")
    args = ["--specimen", str(specimen), "--materials", str(materials), "--out", folder]
    if not progress:
        args.append("--quiet")
    args += _args(options, refused=("json", "quiet"))
    doc = _arrays(_mixlab.lab(str(test), args))
    doc["out"] = folder
    curve = os.path.join(folder, "force_displacement.csv")
    if os.path.exists(curve):
        doc["force_displacement"] = _table(curve)
    for stage in doc.get("stages", []):
        table = os.path.join(folder, stage.get("contacts", ""))
        if stage.get("contacts") and os.path.exists(table):
            stage["contacts_table"] = _table(table)
    return doc


def presets():
    """The shipped materials presets (``mixlab presets --json``): a list of dicts with name,
    file_name, file, kind, pixel_mm, aggregate, mixture, calibration_target, status, by_name."""
    return _mixlab.presets()


def resolve_materials(name_or_path, pixel_mm):
    """The TOML file a --materials value names at this pixel size (mm)."""
    return _mixlab.resolve_materials(str(name_or_path), float(pixel_mm))


def data_dir():
    """The shipped data folder (presets, gradations, seed tables, examples, reference data)."""
    return _mixlab.data_dir()
