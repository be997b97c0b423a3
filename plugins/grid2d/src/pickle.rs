//! A reader of the original package's instance files: Python pickles of
//! `(board, start, goal)`, the board a NumPy array (`docs/original/grid2d.md` §1.2).
//!
//! It is not an unpickler. It runs the few pickle opcodes those files use on a stack
//! of plain values and admits exactly three globals, the ones NumPy's array
//! reconstruction needs (`numpy.core.multiarray._reconstruct`, `numpy.ndarray`,
//! `numpy.dtype`), each applied only in the shape NumPy writes. Any other opcode or
//! global, whatever the file says, is an error: nothing is ever called or imported.

use std::rc::Rc;

use opof_sdk::{bail, Result};

/// The largest instance file read.
pub const MAX_FILE_BYTES: usize = 1 << 20;

/// The deepest nesting of tuples read (an instance file nests three deep).
pub const MAX_DEPTH: usize = 32;

/// The most values the stack and the memo hold together (an instance file has about 30).
pub const MAX_VALUES: usize = 1 << 16;

/// A NumPy array of integers, in C order.
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// Its shape.
    pub shape: Vec<usize>,
    /// Its elements, widened.
    pub data: Vec<i64>,
}

/// One value on the pickle machine's stack. Payloads are shared, never copied: the
/// memo's `GET` opcodes hand out the stored value again, so a file that fetches one
/// tuple many times costs a reference count each time, not a copy.
#[derive(Clone, Debug, PartialEq)]
enum Value {
    None,
    Bool(bool),
    Int(i64),
    Str(Rc<str>),
    Bytes(Rc<[u8]>),
    Tuple(Tuple),
    Global(Global),
    /// `_reconstruct(ndarray, ...)` before its state is set.
    EmptyArray,
    /// `dtype(descr, ...)`: the type code (`u1`, `i8`...) and byte order.
    Dtype(Rc<str>, char),
    Array(Rc<Array>),
    Mark,
}

/// A tuple's items and how deeply it nests (1 for a tuple of scalars).
#[derive(Clone, Debug, PartialEq)]
struct Tuple {
    items: Rc<[Value]>,
    depth: usize,
}

impl Tuple {
    /// The tuple of `items`, refused if it would nest deeper than [`MAX_DEPTH`].
    fn value(items: Vec<Value>) -> Result<Value> {
        let inner = items.iter().map(Value::depth).max().unwrap_or(0);
        if inner >= MAX_DEPTH {
            bail!("it nests tuples more than {MAX_DEPTH} deep");
        }
        Ok(Value::Tuple(Tuple {
            items: items.into(),
            depth: inner + 1,
        }))
    }
}

impl Value {
    fn depth(&self) -> usize {
        match self {
            Value::Tuple(t) => t.depth,
            _ => 0,
        }
    }
}

/// The globals admitted.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Global {
    Reconstruct,
    NdArray,
    Dtype,
}

fn global(module: &str, name: &str) -> Result<Global> {
    Ok(match (module, name) {
        ("numpy.core.multiarray" | "numpy._core.multiarray", "_reconstruct") => Global::Reconstruct,
        ("numpy", "ndarray") => Global::NdArray,
        ("numpy", "dtype") => Global::Dtype,
        _ => bail!("it names {module}.{name}, and only NumPy arrays are read"),
    })
}

/// The pickle's bytes, read from the front.
struct Input<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Input<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            bail!("it ends in the middle of an opcode");
        };
        let out = &self.bytes[self.at..end];
        self.at = end;
        Ok(out)
    }

    fn byte(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }

    fn u16(&mut self) -> Result<usize> {
        Ok(u16::from_le_bytes(self.take(2)?.try_into().expect("2 bytes")) as usize)
    }

    fn u32(&mut self) -> Result<usize> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4 bytes")) as usize)
    }

    fn text(&mut self, n: usize) -> Result<Rc<str>> {
        match std::str::from_utf8(self.take(n)?) {
            Ok(text) => Ok(text.into()),
            Err(_) => bail!("a string that is not UTF-8"),
        }
    }
}

/// Runs the pickle in `bytes`; returns the value it leaves.
fn run(bytes: &[u8]) -> Result<Value> {
    if bytes.len() > MAX_FILE_BYTES {
        bail!("it is larger than {} KiB", MAX_FILE_BYTES >> 10);
    }
    let mut input = Input { bytes, at: 0 };
    let mut stack: Vec<Value> = Vec::new();
    let mut memo: Vec<Value> = Vec::new();
    let pop = |stack: &mut Vec<Value>| match stack.pop() {
        Some(Value::Mark) | None => bail!("an opcode found too few values"),
        Some(value) => Ok(value),
    };
    let since_mark = |stack: &mut Vec<Value>| -> Result<Vec<Value>> {
        let Some(mark) = stack.iter().rposition(|v| *v == Value::Mark) else {
            bail!("a tuple without its mark");
        };
        let items = stack.split_off(mark + 1);
        stack.pop();
        Ok(items)
    };
    loop {
        if stack.len() + memo.len() > MAX_VALUES {
            bail!("it holds more than {MAX_VALUES} values");
        }
        let opcode = input.byte()?;
        match opcode {
            0x80 => {
                // PROTO
                if input.byte()? > 5 {
                    bail!("an unknown pickle protocol");
                }
            }
            0x95 => {
                // FRAME: a length prefix only.
                input.take(8)?;
            }
            0x8c => {
                // SHORT_BINUNICODE
                let n = input.byte()? as usize;
                stack.push(Value::Str(input.text(n)?));
            }
            b'X' => {
                // BINUNICODE
                let n = input.u32()?;
                stack.push(Value::Str(input.text(n)?));
            }
            b'C' => {
                // SHORT_BINBYTES
                let n = input.byte()? as usize;
                stack.push(Value::Bytes(input.take(n)?.into()));
            }
            b'B' => {
                // BINBYTES
                let n = input.u32()?;
                stack.push(Value::Bytes(input.take(n)?.into()));
            }
            b'K' => stack.push(Value::Int(input.byte()? as i64)),
            b'M' => stack.push(Value::Int(input.u16()? as i64)),
            b'J' => {
                let bytes = input.take(4)?.try_into().expect("4 bytes");
                stack.push(Value::Int(i32::from_le_bytes(bytes) as i64));
            }
            b'N' => stack.push(Value::None),
            0x88 => stack.push(Value::Bool(true)),
            0x89 => stack.push(Value::Bool(false)),
            b'(' => stack.push(Value::Mark),
            b')' => stack.push(Tuple::value(Vec::new())?),
            b't' => {
                let items = since_mark(&mut stack)?;
                stack.push(Tuple::value(items)?);
            }
            0x85..=0x87 => {
                // TUPLE1, TUPLE2, TUPLE3
                let n = (opcode - 0x84) as usize;
                let mut items: Vec<Value> =
                    (0..n).map(|_| pop(&mut stack)).collect::<Result<_>>()?;
                items.reverse();
                stack.push(Tuple::value(items)?);
            }
            0x94 => {
                // MEMOIZE
                let Some(top) = stack.last() else {
                    bail!("MEMOIZE on an empty stack");
                };
                memo.push(top.clone());
            }
            b'q' | b'r' => {
                // BINPUT, LONG_BINPUT
                let index = match opcode {
                    b'q' => input.byte()? as usize,
                    _ => input.u32()?,
                };
                let Some(top) = stack.last().cloned() else {
                    bail!("PUT on an empty stack");
                };
                if index > memo.len() {
                    bail!("a memo index out of order");
                }
                match memo.get_mut(index) {
                    Some(slot) => *slot = top,
                    None => memo.push(top),
                }
            }
            b'h' | b'j' => {
                // BINGET, LONG_BINGET
                let index = match opcode {
                    b'h' => input.byte()? as usize,
                    _ => input.u32()?,
                };
                let Some(value) = memo.get(index) else {
                    bail!("a memo index that was never stored");
                };
                stack.push(value.clone());
            }
            0x93 => {
                // STACK_GLOBAL
                let (name, module) = (pop(&mut stack)?, pop(&mut stack)?);
                let (Value::Str(module), Value::Str(name)) = (module, name) else {
                    bail!("a global named by values that are not strings");
                };
                stack.push(Value::Global(global(&module, &name)?));
            }
            b'R' => {
                // REDUCE
                let (args, callable) = (pop(&mut stack)?, pop(&mut stack)?);
                stack.push(reduce(callable, args)?);
            }
            b'b' => {
                // BUILD
                let (state, object) = (pop(&mut stack)?, pop(&mut stack)?);
                stack.push(build(object, state)?);
            }
            b'.' => {
                return match (stack.pop(), stack.is_empty()) {
                    (Some(value), true) if value != Value::Mark => Ok(value),
                    _ => bail!("it does not end with one value"),
                }
            }
            other => bail!("it uses pickle opcode 0x{other:02x}, which instance files do not"),
        }
    }
}

/// `callable(*args)`, for the admitted globals in the shapes NumPy writes.
fn reduce(callable: Value, args: Value) -> Result<Value> {
    let Value::Tuple(args) = args else {
        bail!("a call whose arguments are not a tuple");
    };
    match (callable, &args.items[..]) {
        (
            Value::Global(Global::Reconstruct),
            [Value::Global(Global::NdArray), Value::Tuple(_), Value::Bytes(_)],
        ) => Ok(Value::EmptyArray),
        (Value::Global(Global::Dtype), [Value::Str(code), Value::Bool(_), Value::Bool(_)]) => {
            Ok(Value::Dtype(code.clone(), '|'))
        }
        _ => bail!("a call that is not NumPy's array reconstruction"),
    }
}

/// `object.__setstate__(state)`, for arrays and dtypes.
fn build(object: Value, state: Value) -> Result<Value> {
    let Value::Tuple(state) = state else {
        bail!("a state that is not a tuple");
    };
    match (object, &state.items[..]) {
        (Value::Dtype(code, _), [Value::Int(_), Value::Str(order), ..]) => {
            let order = order.chars().next().unwrap_or('|');
            Ok(Value::Dtype(code, order))
        }
        (
            Value::EmptyArray,
            [Value::Int(_), Value::Tuple(shape), Value::Dtype(code, order), Value::Bool(fortran), Value::Bytes(raw)],
        ) => {
            if *fortran {
                bail!("an array in Fortran order");
            }
            let shape: Vec<usize> = shape
                .items
                .iter()
                .map(|d| match d {
                    Value::Int(n) if *n >= 0 => Ok(*n as usize),
                    _ => bail!("an array shape that is not a tuple of sizes"),
                })
                .collect::<Result<_>>()?;
            let Some(count) = shape.iter().try_fold(1usize, |n, &d| n.checked_mul(d)) else {
                bail!("an array shape whose size overflows");
            };
            Ok(Value::Array(Rc::new(Array {
                data: elements(code, *order, raw, count)?,
                shape,
            })))
        }
        _ => bail!("a state that does not set up a NumPy array"),
    }
}

/// The integers of an array of type `code` (`u1`, `i1`, `b1`, `i2`, `u4`, `i8`...).
fn elements(code: &str, order: char, raw: &[u8], count: usize) -> Result<Vec<i64>> {
    let (kind, width) = code.split_at(code.len().min(1));
    let width: usize = match width.parse() {
        Ok(w @ (1 | 2 | 4 | 8)) => w,
        _ => bail!("an array of type {code}, not of integers"),
    };
    if !matches!(kind, "u" | "i" | "b") || (width > 1 && order == '>') {
        bail!("an array of type {order}{code}, not of little-endian integers");
    }
    if count.checked_mul(width) != Some(raw.len()) {
        bail!(
            "an array of {count} elements with {} bytes of data",
            raw.len()
        );
    }
    Ok(raw
        .chunks_exact(width)
        .map(|c| {
            let mut bytes = [0u8; 8];
            bytes[..width].copy_from_slice(c);
            let value = i64::from_le_bytes(bytes);
            match kind == "i" {
                // Sign-extend from `width` bytes.
                true => (value << (64 - 8 * width)) >> (64 - 8 * width),
                false => value,
            }
        })
        .collect())
}

/// An instance as the original stores it: the board (row-major, `rows × cols`), the
/// start and the goal (`(row, col)`).
#[derive(Debug, PartialEq)]
pub struct Instance {
    /// The board's shape.
    pub shape: [usize; 2],
    /// Its cells, non-zero where blocked.
    pub board: Vec<i64>,
    /// `(row, col)` of the start.
    pub start: [i64; 2],
    /// `(row, col)` of the goal.
    pub goal: [i64; 2],
}

/// Reads one instance file's bytes.
pub fn instance(bytes: &[u8]) -> Result<Instance> {
    let value = run(bytes).map_err(|e| e.context("not an opof-grid2d instance pickle"))?;
    let point = |v: &Value| match v {
        Value::Tuple(p) => match &p.items[..] {
            [Value::Int(r), Value::Int(c)] => Some([*r, *c]),
            _ => None,
        },
        _ => None,
    };
    if let Value::Tuple(items) = &value {
        if let [Value::Array(board), start, goal] = &items.items[..] {
            if let ([rows, cols], Some(start), Some(goal)) =
                (board.shape.as_slice(), point(start), point(goal))
            {
                return Ok(Instance {
                    shape: [*rows, *cols],
                    board: board.data.clone(),
                    start,
                    goal,
                });
            }
        }
    }
    bail!("not an opof-grid2d instance pickle: it holds no (board, start, goal)")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first test instance of the original's `maze2d/5` (188 bytes, as shipped).
    const MAZE: &[u8] = b"\x80\x04\x95\xb1\x00\x00\x00\x00\x00\x00\x00\x8c\x15numpy.core.multiarray\x94\x8c\x0c_reconstruct\x94\x93\x94\x8c\x05numpy\x94\x8c\x07ndarray\x94\x93\x94K\x00\x85\x94C\x01b\x94\x87\x94R\x94(K\x01K\x05K\x05\x86\x94h\x03\x8c\x05dtype\x94\x93\x94\x8c\x02i1\x94\x89\x88\x87\x94R\x94(K\x03\x8c\x01|\x94NNNJ\xff\xff\xff\xffJ\xff\xff\xff\xffK\x00t\x94b\x89C\x19\x00\x01\x00\x01\x00\x00\x01\x00\x01\x00\x00\x00\x00\x00\x00\x00\x01\x00\x01\x00\x00\x01\x00\x01\x00\x94t\x94bK\x02K\x03\x86\x94K\x00K\x02\x86\x94\x87\x94.";

    #[test]
    fn a_shipped_instance_is_read_cell_by_cell() {
        let read = instance(MAZE).unwrap();
        assert_eq!(read.shape, [5, 5]);
        #[rustfmt::skip]
        let board = vec![
            0, 1, 0, 1, 0,
            0, 1, 0, 1, 0,
            0, 0, 0, 0, 0,
            0, 1, 0, 1, 0,
            0, 1, 0, 1, 0,
        ];
        assert_eq!(read.board, board);
        assert_eq!((read.start, read.goal), ([2, 3], [0, 2]));
    }

    #[test]
    fn anything_but_numpy_arrays_is_refused() {
        // `os.system('true')` as protocol 4 writes it.
        let call = b"\x80\x04\x95\x1d\x00\x00\x00\x00\x00\x00\x00\x8c\x05posix\x94\x8c\x06system\x94\x93\x94\x8c\x04true\x94\x85\x94R\x94.";
        let message = instance(call).unwrap_err().to_string();
        assert!(message.contains("only NumPy arrays are read"), "{message}");
        // The protocol-0 GLOBAL opcode, and every other opcode outside the set.
        let message = instance(b"cos\nsystem\n(S'true'\ntR.")
            .unwrap_err()
            .to_string();
        assert!(message.contains("opcode 0x63"), "{message}");
        // Cut short anywhere, and with bytes after the end.
        for end in 0..MAZE.len() {
            assert!(instance(&MAZE[..end]).is_err(), "{end}");
        }
        // `_reconstruct` called with something else than ndarray.
        let twisted = MAZE
            .windows(7)
            .position(|w| w == b"ndarray")
            .map(|at| {
                let mut bytes = MAZE.to_vec();
                bytes[at..at + 7].copy_from_slice(b"ndarraz");
                bytes
            })
            .unwrap();
        assert!(instance(&twisted).is_err());
    }

    /// A pickle that starts from `()` and, `times` over, stores the top in the memo,
    /// fetches it back and pairs the two: 2^times leaves in a file of 4 bytes each.
    fn doubling(times: usize) -> Vec<u8> {
        let mut bytes = b"\x80\x04)".to_vec();
        for _ in 0..times {
            bytes.extend_from_slice(b"q\x00h\x00\x86");
        }
        bytes.push(b'.');
        bytes
    }

    #[test]
    fn memo_fetches_share_instead_of_copying() {
        // 30 doublings: a billion leaves if copied; shared, it is 31 small tuples.
        let message = instance(&doubling(30)).unwrap_err().to_string();
        assert!(
            message.contains("holds no (board, start, goal)"),
            "{message}"
        );
        let message = instance(&doubling(40)).unwrap_err().to_string();
        assert!(message.contains("more than 32 deep"), "{message}");
    }

    #[test]
    fn deep_nesting_and_many_values_are_refused_in_one_line() {
        // A megabyte of TUPLE1 around one integer.
        let mut nested = b"\x80\x04K\x00".to_vec();
        nested.resize(MAX_FILE_BYTES - 1, 0x85);
        nested.push(b'.');
        let message = instance(&nested).unwrap_err().to_string();
        assert!(message.contains("more than 32 deep"), "{message}");
        let mut many = b"\x80\x04".to_vec();
        many.resize(MAX_VALUES + 10, b'N');
        let message = instance(&many).unwrap_err().to_string();
        assert!(message.contains("more than 65536 values"), "{message}");
        assert!(!message.contains('\n'), "{message}");
    }

    #[test]
    fn an_array_whose_shape_overflows_is_refused() {
        let state = [
            Value::Int(1),
            Tuple::value(vec![Value::Int(i64::MAX), Value::Int(4)]).unwrap(),
            Value::Dtype("i1".into(), '|'),
            Value::Bool(false),
            Value::Bytes(Rc::from(&[0u8; 4][..])),
        ];
        let message = build(Value::EmptyArray, Tuple::value(state.to_vec()).unwrap())
            .unwrap_err()
            .to_string();
        assert!(message.contains("overflows"), "{message}");
    }

    #[test]
    fn integer_types_widen_with_their_sign() {
        assert_eq!(elements("i1", '|', &[0xff, 1], 2).unwrap(), [-1, 1]);
        assert_eq!(elements("u1", '|', &[0xff], 1).unwrap(), [255]);
        assert_eq!(elements("i2", '<', &[0xfe, 0xff], 1).unwrap(), [-2]);
        assert_eq!(elements("i8", '<', &7i64.to_le_bytes(), 1).unwrap(), [7]);
        assert!(elements("f8", '<', &[0; 8], 1).is_err());
        assert!(elements("i4", '>', &[0; 4], 1).is_err());
        assert!(elements("u1", '|', &[0; 3], 2).is_err());
    }
}
