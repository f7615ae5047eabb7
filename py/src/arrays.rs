//! numpy in, numpy out: argument conversion, shape checks, broadcasting over leading axes and the row loop
//! every vectorised wrapper shares.
//!
//! A wrapper declares each argument's *inner* shape (`[4]` for a quaternion, `[3]` for a vector, `[3, 3]`
//! for a matrix, `[]` for a scalar). Any leading axes are batch axes and are broadcast with numpy's rules,
//! so `multiply(q (4,), p (N, 4))` works. Inputs are converted with `numpy.asarray(x, dtype=float64)`
//! (lists, tuples, ints are fine), must be finite, and errors name the argument and the row.

use crate::errors::input_error;
use numpy::ndarray::{ArrayD, ArrayViewD, Axis, CowArray, IxDyn, Slice};
use numpy::{
    Element, IntoPyArray, PyArray1, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods,
    PyReadonlyArrayDyn, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::IntoPyObjectExt;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyBytes, PyFloat, PyInt, PyList, PyString, PyTuple};

/// One argument of a vectorised call.
pub struct Arg<'a, 'py> {
    /// The Python object passed.
    pub obj: &'a Bound<'py, PyAny>,
    /// Its Python parameter name (used in messages).
    pub name: &'static str,
    /// Shape of one element (`[4]` quaternion, `[3]` vector, `[3, 3]` matrix, `[]` scalar).
    pub inner: &'static [usize],
    /// Reject NaN/Inf with `InputError` (true for every math argument; false lets the row function see
    /// them, e.g. `quat.is_valid`).
    pub finite: bool,
}

/// Shorthand constructor of an [`Arg`].
pub fn arg<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
    name: &'static str,
    inner: &'static [usize],
) -> Arg<'a, 'py> {
    Arg {
        obj,
        name,
        inner,
        finite: true,
    }
}

/// An [`Arg`] whose non-finite values are passed to the row function instead of raising.
pub fn arg_nonfinite<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
    name: &'static str,
    inner: &'static [usize],
) -> Arg<'a, 'py> {
    Arg {
        obj,
        name,
        inner,
        finite: false,
    }
}

pub fn shape_str(s: &[usize]) -> String {
    match s {
        [] => "()".to_owned(),
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(|n| n.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

fn inner_str(inner: &[usize]) -> String {
    if inner.is_empty() {
        "a scalar or an array of scalars".to_owned()
    } else {
        let parts: Vec<String> = inner.iter().map(|n| n.to_string()).collect();
        format!("shape {} or (..., {})", shape_str(inner), parts.join(", "))
    }
}

/// The numpy dtype kinds a float argument accepts: bool, signed and unsigned integer, float.
pub const NUMERIC_KINDS: &str = "biuf";

/// What a numpy dtype kind holds, for messages.
pub fn kind_name(kind: char) -> &'static str {
    match kind {
        'U' | 'S' => "strings",
        'M' => "dates (datetime64)",
        'm' => "time spans (timedelta64)",
        'c' => "complex numbers",
        'O' => "Python objects",
        'V' => "records",
        'b' => "booleans",
        _ => "values of another kind",
    }
}

/// `obj` as a numpy array of a numeric dtype (`kinds`: the numpy kind letters accepted), converted to
/// float64. A string, or an array of strings, dates, complex numbers or objects, raises `InputError`
/// naming `name` and what is allowed: numpy's own cast would read `"10"` as 10, a date as its tick
/// count and drop an imaginary part.
pub fn numeric_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    kinds: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = obj.py();
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.clone());
    }
    let allowed = if kinds.contains('b') {
        "allowed: a real number or an array of real numbers"
    } else {
        "allowed: a real number or an array of real numbers (not bool)"
    };
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
        return Err(input_error(
            py,
            format!("`{name}` = {}: a string; {allowed}", short_repr(obj)),
        ));
    }
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let asarray = ASARRAY.import(py, "numpy", "asarray")?;
    let cannot = |e: &dyn std::fmt::Display| {
        input_error(
            py,
            format!("`{name}` cannot be converted to a float array: {e}; {allowed}"),
        )
    };
    let raw = asarray.call1((obj,)).map_err(|e| cannot(&e))?;
    let kind = raw
        .cast::<PyUntypedArray>()
        .map(|a| char::from(a.dtype().kind()))
        .map_err(|e| cannot(&e))?;
    if !kinds.contains(kind) {
        return Err(input_error(
            py,
            format!(
                "`{name}` = {}: holds {}; {allowed}",
                short_repr(obj),
                kind_name(kind)
            ),
        ));
    }
    asarray
        .call1((raw, "float64"))
        .map_err(|e| cannot(&e))?
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|_| input_error(py, format!("`{name}` cannot be converted to a float array")))
}

/// `repr(obj)`, cut to 60 characters.
pub fn short_repr(obj: &Bound<'_, PyAny>) -> String {
    let r = obj
        .repr()
        .map_or_else(|_| "?".to_owned(), |r| r.to_string());
    if r.chars().count() > 60 {
        format!("{}...", r.chars().take(60).collect::<String>())
    } else {
        r
    }
}

/// Converts `obj` to a float64 ndarray (no copy when it already is one); strings, dates, complex numbers
/// and objects are refused ([`numeric_array`]).
pub fn to_f64_array<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    numeric_array(obj, name, NUMERIC_KINDS)
}

/// An argument's values: a borrowed numpy array, or a small owned array built without numpy from a
/// Python float/int or a flat list/tuple (the common single-sample call; about 1 µs cheaper than
/// `numpy.asarray`).
enum Held<'py> {
    Ro(PyReadonlyArrayDyn<'py, f64>),
    Own(ArrayD<f64>),
}

impl Held<'_> {
    fn view(&self) -> ArrayViewD<'_, f64> {
        match self {
            Held::Ro(r) => r.as_array(),
            Held::Own(a) => a.view(),
        }
    }
}

fn hold<'py>(obj: &Bound<'py, PyAny>, name: &str, inner: &[usize]) -> PyResult<Held<'py>> {
    let py = obj.py();
    let busy = |e: numpy::BorrowError| {
        input_error(py, format!("`{name}` is being written elsewhere: {e}"))
    };
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return a.try_readonly().map(Held::Ro).map_err(busy);
    }
    if inner.is_empty() && (obj.is_instance_of::<PyFloat>() || obj.is_instance_of::<PyInt>()) {
        if let Ok(x) = obj.extract::<f64>() {
            return Ok(Held::Own(ArrayD::from_elem(IxDyn(&[]), x)));
        }
    }
    if inner.len() == 1 && (obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>()) {
        if let Ok(v) = obj.extract::<Vec<f64>>() {
            let n = v.len();
            if let Ok(a) = ArrayD::from_shape_vec(IxDyn(&[n]), v) {
                return Ok(Held::Own(a));
            }
        }
    }
    to_f64_array(obj, name)?
        .try_readonly()
        .map(Held::Ro)
        .map_err(busy)
}

/// numpy broadcasting of two leading shapes.
fn broadcast(a: &[usize], b: &[usize]) -> Option<Vec<usize>> {
    let n = a.len().max(b.len());
    let mut out = vec![0; n];
    for (k, o) in out.iter_mut().rev().enumerate() {
        let x = if k < a.len() {
            a.get(a.len() - 1 - k).copied().unwrap_or(1)
        } else {
            1
        };
        let y = if k < b.len() {
            b.get(b.len() - 1 - k).copied().unwrap_or(1)
        } else {
            1
        };
        *o = if x == y || y == 1 {
            x
        } else if x == 1 {
            y
        } else {
            return None;
        };
    }
    Some(out)
}

/// Flat row number → numpy index text, for messages: `[2, 1]`.
fn row_index(lead: &[usize], mut r: usize) -> String {
    let mut idx = vec![0; lead.len()];
    for (i, n) in idx.iter_mut().zip(lead.iter()).rev() {
        if *n > 0 {
            *i = r % n;
            r /= n;
        }
    }
    format!(
        "[{}]",
        idx.iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The result of a vectorised call before conversion: its leading (batch) shape and the flat values.
pub struct Mapped<O> {
    /// Broadcast leading shape (empty for an unbatched call).
    pub lead: Vec<usize>,
    /// Output element shape.
    pub out_inner: Vec<usize>,
    /// Row-major values, `prod(lead) * prod(out_inner)` of them.
    pub data: Vec<O>,
}

impl<O: Element> Mapped<O> {
    /// As an ndarray of shape `lead + out_inner`.
    pub fn into_array<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<O>>> {
        if self.lead.is_empty() && self.out_inner.len() == 1 {
            // One element of shape (k,): a plain copy is cheaper than handing numpy the Vec.
            return Ok(PyArray1::from_slice(py, &self.data).to_dyn().clone());
        }
        let shape: Vec<usize> = self
            .lead
            .iter()
            .chain(self.out_inner.iter())
            .copied()
            .collect();
        let a = ArrayD::from_shape_vec(IxDyn(&shape), self.data)
            .map_err(|e| input_error(py, format!("internal shape error: {e}")))?;
        Ok(a.into_pyarray(py))
    }

    /// A Python scalar for an unbatched call with scalar output, else an ndarray.
    pub fn into_scalar_or_array<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>>
    where
        O: IntoPyObject<'py> + Copy,
    {
        if self.lead.is_empty() && self.out_inner.is_empty() {
            if let Some(x) = self.data.first() {
                return (*x).into_bound_py_any(py);
            }
        }
        Ok(self.into_array(py)?.into_any())
    }

    /// Splits the last output axis: `(out[..., :k], out[..., k])` (the column `k` loses that axis).
    pub fn head_and_column(self, py: Python<'_>, k: usize) -> PyResult<(ArrayD<O>, ArrayD<O>)>
    where
        O: Clone,
    {
        let shape: Vec<usize> = self
            .lead
            .iter()
            .chain(self.out_inner.iter())
            .copied()
            .collect();
        let a = ArrayD::from_shape_vec(IxDyn(&shape), self.data)
            .map_err(|e| input_error(py, format!("internal shape error: {e}")))?;
        let last = Axis(shape.len().saturating_sub(1));
        if shape.last().copied().unwrap_or(0) <= k {
            return Err(input_error(py, "internal shape error: column out of range"));
        }
        let head = a.slice_axis(last, Slice::from(..k)).to_owned();
        let col = a.index_axis(last, k).to_owned();
        Ok((head, col))
    }
}

/// A 0-d array as a Python scalar, any other as an ndarray.
pub fn scalar_or_array<'py, O>(py: Python<'py>, a: ArrayD<O>) -> PyResult<Bound<'py, PyAny>>
where
    O: Element + Copy + IntoPyObject<'py>,
{
    if a.ndim() == 0 {
        if let Some(x) = a.iter().next() {
            return (*x).into_bound_py_any(py);
        }
    }
    Ok(a.into_pyarray(py).into_any())
}

/// Three floats from a numpy array of shape (3,), a list or a tuple. NaN/Inf are passed through (a law's
/// step must see them and report them in its status); a wrong length raises `InputError`.
pub fn vec3_any(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; 3]> {
    let py = obj.py();
    let bad = || input_error(py, format!("`{name}` must be 3 floats (shape (3,))"));
    if let Ok(a) = obj.cast::<numpy::PyArray1<f64>>() {
        let ro = a.try_readonly().map_err(|_| bad())?;
        let v = ro.as_array();
        let mut it = v.iter();
        return match (it.next(), it.next(), it.next(), it.next()) {
            (Some(x), Some(y), Some(z), None) => Ok([*x, *y, *z]),
            _ => Err(bad()),
        };
    }
    if let Ok(v) = obj.extract::<[f64; 3]>() {
        return Ok(v);
    }
    let a = to_f64_array(obj, name)?;
    let ro = a.try_readonly().map_err(|_| bad())?;
    let v = ro.as_array();
    if v.shape() != [3] {
        return Err(bad());
    }
    let mut it = v.iter();
    match (it.next(), it.next(), it.next()) {
        (Some(x), Some(y), Some(z)) => Ok([*x, *y, *z]),
        _ => Err(bad()),
    }
}

/// Applies `f` to every broadcast row of the arguments.
///
/// `f(rows, out)` receives one row of each argument (flattened inner element, all finite) and writes one
/// output element (`prod(out_inner)` values); it returns `Err(reason)` for a degenerate row, which is
/// raised as `InputError("`name`[row]: reason")` naming the first argument.
pub fn map<'py, const N: usize, O, F>(
    py: Python<'py>,
    args: [Arg<'_, 'py>; N],
    out_inner: &[usize],
    mut f: F,
) -> PyResult<Mapped<O>>
where
    O: Copy + Default,
    F: FnMut([&[f64]; N], &mut [O]) -> Result<(), String>,
{
    let mut held = Vec::with_capacity(N);
    let mut lead: Vec<usize> = Vec::new();
    for a in args.iter() {
        let h = hold(a.obj, a.name, a.inner)?;
        let shape = h.view().shape().to_vec();
        let nd = shape.len();
        let k = a.inner.len();
        let ok = nd >= k && shape.get(nd - k..) == Some(a.inner);
        if !ok {
            return Err(input_error(
                py,
                format!(
                    "`{}` must have {}; got shape {}",
                    a.name,
                    inner_str(a.inner),
                    shape_str(&shape)
                ),
            ));
        }
        let this_lead = shape.get(..nd - k).unwrap_or(&[]).to_vec();
        lead = broadcast(&lead, &this_lead).ok_or_else(|| {
            input_error(
                py,
                format!(
                    "`{}` has batch shape {} that does not broadcast with the other arguments' {}",
                    a.name,
                    shape_str(&this_lead),
                    shape_str(&lead)
                ),
            )
        })?;
        held.push(h);
    }
    let rows: usize = lead.iter().product();
    let mut datas: Vec<CowArray<'_, f64, IxDyn>> = Vec::with_capacity(N);
    let mut widths: Vec<usize> = Vec::with_capacity(N);
    for (a, h) in args.iter().zip(held.iter()) {
        let view = h.view();
        let bad = if a.finite {
            view.iter().position(|x| !x.is_finite())
        } else {
            None
        };
        if let Some(pos) = bad {
            let width: usize = a.inner.iter().product();
            let own_lead = view
                .shape()
                .get(..view.ndim() - a.inner.len())
                .unwrap_or(&[]);
            let at = if own_lead.is_empty() {
                String::new()
            } else {
                row_index(own_lead, pos / width.max(1))
            };
            return Err(input_error(
                py,
                format!("`{}`{at} contains NaN or Inf", a.name),
            ));
        }
        let full: Vec<usize> = lead.iter().chain(a.inner.iter()).copied().collect();
        let cow = if view.shape() == full.as_slice() && view.is_standard_layout() {
            CowArray::from(view)
        } else {
            let b = view.broadcast(IxDyn(&full)).ok_or_else(|| {
                input_error(
                    py,
                    format!("`{}` cannot be broadcast to {}", a.name, shape_str(&full)),
                )
            })?;
            CowArray::from(b.as_standard_layout().into_owned())
        };
        datas.push(cow);
        widths.push(a.inner.iter().product());
    }
    let out_width: usize = out_inner.iter().product();
    let mut out = vec![O::default(); rows * out_width];
    let slices: Vec<&[f64]> = datas.iter().map(|d| d.as_slice().unwrap_or(&[])).collect();
    for (r, chunk) in out.chunks_exact_mut(out_width.max(1)).enumerate() {
        let row: [&[f64]; N] = std::array::from_fn(|i| {
            let w = widths.get(i).copied().unwrap_or(0);
            slices
                .get(i)
                .and_then(|s| s.get(r * w..(r + 1) * w))
                .unwrap_or(&[])
        });
        if let Err(reason) = f(row, chunk) {
            let name = args.first().map(|a| a.name).unwrap_or("argument");
            let at = if lead.is_empty() {
                String::new()
            } else {
                row_index(&lead, r)
            };
            return Err(input_error(py, format!("`{name}`{at}: {reason}")));
        }
    }
    Ok(Mapped {
        lead,
        out_inner: out_inner.to_vec(),
        data: out,
    })
}

/// A row as a fixed-size array (the wrappers' row length is fixed by the declared inner shape).
pub fn fixed<const K: usize>(row: &[f64]) -> Result<[f64; K], String> {
    row.try_into()
        .map_err(|_| format!("internal error: expected {K} values, got {}", row.len()))
}

/// First (only) value of a scalar row.
pub fn scalar(row: &[f64]) -> Result<f64, String> {
    row.first()
        .copied()
        .ok_or_else(|| "internal error: empty scalar row".to_owned())
}

/// How a column group of a [`split`] output is returned.
#[derive(Clone, Copy)]
pub enum Col {
    /// float64 values; `Col::F(0)` is one scalar per row (the axis is dropped), `Col::F(k)` a (..., k) array.
    F(usize),
    /// One unsigned integer (status bits) per row.
    U,
}

impl Col {
    fn width(self) -> usize {
        match self {
            Col::F(0) | Col::U => 1,
            Col::F(k) => k,
        }
    }
}

/// Splits the flat rows of a vectorised call (`out_inner = [sum of widths]`) into named numpy arrays of the
/// batch shape (+ the group width), or Python scalars / (k,) arrays for an unbatched call.
pub fn split<'py>(
    py: Python<'py>,
    m: Mapped<f64>,
    cols: &[(&str, Col)],
) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
    let width: usize = cols.iter().map(|(_, c)| c.width()).sum();
    if m.out_inner.as_slice() != [width] {
        return Err(input_error(py, "internal shape error: column widths"));
    }
    let rows: usize = m.lead.iter().product();
    let d = pyo3::types::PyDict::new(py);
    let mut start = 0;
    for (name, c) in cols {
        let w = c.width();
        let mut vals: Vec<f64> = Vec::with_capacity(rows * w);
        for row in m.data.chunks_exact(width.max(1)) {
            vals.extend_from_slice(row.get(start..start + w).unwrap_or(&[]));
        }
        start += w;
        let mut shape = m.lead.clone();
        if let Col::F(k) = c {
            if *k > 0 {
                shape.push(*k);
            }
        }
        let bad =
            |e: numpy::ndarray::ShapeError| input_error(py, format!("internal shape error: {e}"));
        let obj: Bound<'py, PyAny> = match c {
            Col::F(_) => {
                let a = ArrayD::from_shape_vec(IxDyn(&shape), vals).map_err(bad)?;
                scalar_or_array(py, a)?
            }
            Col::U => {
                let v: Vec<u32> = vals.iter().map(|x| *x as u32).collect();
                let a = ArrayD::from_shape_vec(IxDyn(&shape), v).map_err(bad)?;
                scalar_or_array(py, a)?
            }
        };
        d.set_item(*name, obj)?;
    }
    Ok(d)
}

/// [`split`] for a query whose flight function may have no value (it returns `None`, or a flag says the
/// output is not valid). One rule across the API: a row with no value is written as NaN in every column
/// by its row function; an unbatched call with no value returns `None`; a batched call returns the arrays
/// with those rows NaN (select them with `np.isnan(out[key][..., 0])`). No `valid` flag is returned.
pub fn split_or_none<'py>(
    py: Python<'py>,
    m: Mapped<f64>,
    cols: &[(&str, Col)],
) -> PyResult<Option<Bound<'py, pyo3::types::PyDict>>> {
    if m.lead.is_empty() && m.data.first().is_none_or(|x| x.is_nan()) {
        return Ok(None);
    }
    split(py, m, cols).map(Some)
}
