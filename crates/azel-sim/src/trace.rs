//! The recorded time series of a run: preallocated before the loop, one row per
//! recorded sample, columns named with their SI units (`t_s`, `az_rad`, ...).
//!
//! CSV numbers: the shortest decimal that reads back to the same `f64` (Rust's
//! `Display`, Steele-White/Grisu shortest round trip), in plain positional form
//! (`0.01`, `-3.5`, `120`) for magnitudes in [1e-5, 1e16), and in exponent form
//! (`1.5e-7`, `2e20`) outside it, where positional form would spell out long
//! runs of zeros. `NaN` and `inf` as Rust writes them (pandas and numpy read both).
//!
//! # Cost
//!
//! The digits come from Żmij (the `zmij` crate, Schubfach-based, the float
//! formatter `serde_json` uses) wherever they are `Display`'s, which is
//! everywhere but at exact ties (those are std's); rows are gathered into blocks
//! of about 64 KiB and written whole. Writing the trace of `azel run
//! fig10-inertial-lugre` (16,001 rows of 22 columns) takes 81 M instructions
//! against 325 M with `write!` per number (118 M with Ryu's digits; callgrind);
//! `cargo bench -p azel-sim --bench trace` times both writers on that trace
//! (8 ms against 29 ms on a loaded 2-core machine).
//! The tests check every number against `Display`/`LowerExp` byte for byte: edge
//! values (zeros, subnormals, every power of ten and two and their neighbours,
//! whole numbers, `k / 1000`), ties, a million random bit patterns and a million
//! signal-sized values, property tests, and (ignored, slow) a hundred million
//! more bit patterns.

use std::io::{self, Write};

/// Rows are written in blocks of at least this many bytes (one `write_all` each).
const BLOCK_BYTES: usize = 1 << 16;
/// The longest number written (`-2.2250738585072014e-308`).
const MAX_NUMBER_BYTES: usize = 24;

/// A table of samples: `columns` names and row-major `data`.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    columns: Vec<&'static str>,
    data: Vec<f64>,
}

impl Trace {
    /// An empty trace with the given columns and room for `rows` rows (the only
    /// allocation; pushing within capacity allocates nothing).
    pub fn with_capacity(columns: Vec<&'static str>, rows: usize) -> Self {
        let n = columns.len();
        Trace {
            columns,
            data: Vec::with_capacity(rows * n),
        }
    }

    /// Column names.
    pub fn columns(&self) -> &[&'static str] {
        &self.columns
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / self.columns.len().max(1)
    }

    /// Whether no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// [`Trace::with_capacity`], or `None` when the memory cannot be had (so a
    /// caller reports it instead of aborting).
    pub fn try_with_capacity(columns: Vec<&'static str>, rows: usize) -> Option<Self> {
        let mut data = Vec::new();
        data.try_reserve_exact(rows.checked_mul(columns.len())?)
            .ok()?;
        Some(Trace { columns, data })
    }

    /// Appends one row (must have one value per column).
    #[inline]
    pub fn push(&mut self, row: &[f64]) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.data.extend_from_slice(row);
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[i * n..(i + 1) * n]
    }

    /// The index of a column by name.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| *c == name)
    }

    /// All values of one column (copied out).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some((0..self.len()).map(|i| self.row(i)[j]).collect())
    }

    /// Writes the trace as CSV with a header row, a block of rows at a time
    /// (nothing the size of the file is held in memory; the blocks are about
    /// 64 KiB, so a `BufWriter` of that capacity passes them straight through).
    /// Numbers as in the module doc.
    pub fn write_csv(&self, mut w: impl Write) -> io::Result<()> {
        writeln!(w, "{}", self.columns.join(","))?;
        let n = self.columns.len();
        if n == 0 {
            return Ok(());
        }
        let mut numbers = Numbers::new();
        let mut block: Vec<u8> = Vec::with_capacity(BLOCK_BYTES + n * (MAX_NUMBER_BYTES + 1));
        for row in self.data.chunks_exact(n) {
            for (j, &v) in row.iter().enumerate() {
                if j > 0 {
                    block.push(b',');
                }
                block.extend_from_slice(numbers.format(v).as_bytes());
            }
            block.push(b'\n');
            if block.len() >= BLOCK_BYTES {
                w.write_all(&block)?;
                block.clear();
            }
        }
        w.write_all(&block)
    }
}

/// Appends `v` as the module doc says: shortest round trip, positional for
/// magnitudes in [1e-5, 1e16) (and zero), exponent form outside.
pub fn push_number(line: &mut String, v: f64) {
    line.push_str(Numbers::new().format(v));
}

/// Writes numbers as the module doc says, with zmij's digits where they are
/// `Display`'s and std's formatting where they might not be.
///
/// Zmij and `Display` both write the shortest decimal that reads back to `v`
/// and, of those, the one nearest `v`, with the ends of the rounding interval
/// included for even significands. They differ only when two shortest decimals
/// are equally near, `v` lying exactly half way between them (zmij, like Ryu,
/// rounds half to even, `Display` does not: `2^-25` is `2.9802322387695312e-8`
/// from zmij and `2.9802322387695313e-8` from std). Such a `v` has a finite
/// decimal expansion one digit longer than the shortest, so of at most 18
/// significant digits; every `v` with so short an expansion, apart from the
/// whole numbers below 2^53 (whose shortest decimal is themselves), is written
/// by std ([`may_tie`]). In a trace that is almost none: most values carry all
/// 53 bits, whose expansions run to dozens of digits.
///
/// Zmij's layout is `Display`'s for finite magnitudes in [1e-5, 1e16) (it
/// switches on the decimal exponent of the shortest digits, which crosses 1e-5
/// and 1e16 exactly where the value does: both are the shortest decimals of
/// their doubles) and `LowerExp`'s outside (`1.5e-7`), with two differences
/// mended here: whole numbers end in `.0` (`120.0`, `-0.0`; `Display` writes
/// `120`, `-0`), and positive exponents carry a `+` (`2e+20`; `LowerExp`
/// writes `2e20`). No other output of zmij ends in `.0`: shortest digits never
/// end in a zero after the point. Non-finite values are `NaN`, `inf`, `-inf`,
/// as in std.
struct Numbers {
    zmij: zmij::Buffer,
    std: String,
}

impl Numbers {
    fn new() -> Self {
        Numbers {
            zmij: zmij::Buffer::new(),
            std: String::with_capacity(MAX_NUMBER_BYTES),
        }
    }

    /// `v` as the module doc says (in `self`'s buffers or a constant string).
    #[inline]
    fn format(&mut self, v: f64) -> &str {
        if may_tie(v) {
            use std::fmt::Write as _;
            self.std.clear();
            let a = v.abs();
            // Writing into a String cannot fail.
            let _ = if (1e-5..1e16).contains(&a) {
                write!(self.std, "{v}")
            } else {
                write!(self.std, "{v:e}")
            };
            return &self.std;
        }
        let s = self.zmij.format(v);
        // A positive exponent, 1e16 and up, is `e+16` from zmij, `e16` from std.
        if v.abs() >= 1e16
            && let Some((mantissa, exponent)) = s.split_once("e+")
        {
            self.std.clear();
            self.std.push_str(mantissa);
            self.std.push('e');
            self.std.push_str(exponent);
            return &self.std;
        }
        s.strip_suffix(".0").unwrap_or(s)
    }
}

/// Whether `v` might lie exactly half way between two shortest decimals: it is
/// finite, not zero, not a whole number below 2^53, and its exact decimal
/// expansion has at most 18 significant digits (a tie's expansion is the
/// shortest decimal's, at most 17 digits, and one digit 5 more).
///
/// `v = m 2^e` with `m` odd. For `e < 0` the expansion is `m 5^-e / 10^-e`, whose
/// significant digits are those of the odd integer `m 5^-e`. For `e >= 0`, `v`
/// is the integer `m 2^e`, whose trailing decimal zeros number
/// `z = min(e, v_5(m))`: its significant digits are those of `v / 10^z`.
fn may_tie(v: f64) -> bool {
    const LIMIT: u128 = 1_000_000_000_000_000_000; // 10^18: 19 digits and more
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    if biased == 0x7ff || (biased == 0 && fraction == 0) {
        return false; // non-finite or zero: no digits to round
    }
    let (mut m, mut e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1 << 52), biased - 1075)
    };
    let tz = m.trailing_zeros();
    m >>= tz;
    e += tz as i32;
    if e < 0 {
        // 5^26 > 10^18 >= m 5^-e needs -e <= 25.
        let j = e.unsigned_abs();
        j <= 25 && u128::from(m) * 5u128.pow(j) < LIMIT
    } else {
        let e = e.unsigned_abs();
        if 64 - m.leading_zeros() + e <= 53 {
            return false; // a whole number below 2^53
        }
        let mut odd = m;
        let mut z = 0;
        while z < e && odd % 5 == 0 {
            odd /= 5;
            z += 1;
        }
        // v / 10^z = odd 2^(e - z), below 10^18 < 2^60 only if e - z < 60.
        e - z < 60 && (u128::from(odd) << (e - z)) < LIMIT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn number(v: f64) -> String {
        let mut s = String::new();
        push_number(&mut s, v);
        s
    }

    #[test]
    fn numbers_are_plain_where_they_fit_and_read_back_exactly() {
        assert_eq!(number(0.01), "0.01");
        assert_eq!(number(3.0 / 1000.0), "0.003");
        assert_eq!(number(-2.5), "-2.5");
        assert_eq!(number(120.0), "120");
        assert_eq!(number(0.0), "0");
        assert_eq!(number(1.5e-7), "1.5e-7");
        assert_eq!(number(2e20), "2e20");
        assert_eq!(number(f64::NAN), "NaN");
        for v in [
            0.1 + 0.2,
            1.0 / 3.0,
            1e-5,
            9.999e15,
            1e16,
            -7.25e-300,
            f64::MAX,
        ] {
            let s = number(v);
            assert_eq!(s.parse::<f64>().expect("parses"), v, "{s}");
        }
    }

    #[test]
    fn time_as_k_over_rate_prints_as_typed() {
        // t_k = k / f_c is the double nearest the decimal k/1000, whose shortest
        // round trip is that decimal; summing 0.001 k times is not (it drifts).
        let cases = [
            (1u32, "0.001"),
            (3, "0.003"),
            (10, "0.01"),
            (123, "0.123"),
            (99_999, "99.999"),
        ];
        for (k, want) in cases {
            assert_eq!(number(f64::from(k) / 1000.0), want);
        }
        let summed = (0..10).fold(0.0, |t, _| t + 0.001);
        assert_ne!(number(summed), "0.01", "accumulation drifts: {summed}");
    }
}

/// The writer against std's formatting, the rule of the module doc spelled with
/// `Display` and `LowerExp` (an independent implementation: Grisu with a
/// Dragon4 fallback): byte for byte, number by number and file by file.
#[cfg(test)]
mod same_as_std {
    use super::*;
    use proptest::prelude::*;
    use rand::{RngCore, SeedableRng};

    /// The module doc's rule with std's formatting (what the writer used to call).
    fn std_number(v: f64) -> String {
        let a = v.abs();
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) {
            format!("{v}")
        } else {
            format!("{v:e}")
        }
    }

    fn ours(v: f64) -> String {
        let mut s = String::new();
        push_number(&mut s, v);
        s
    }

    fn check(v: f64) {
        assert_eq!(ours(v), std_number(v), "bits {:#018x}", v.to_bits());
    }

    /// Zeros, non-finite values, subnormals, the extremes, every power of ten
    /// and of two with the doubles either side (where the layout switches and
    /// where the rounding interval is lopsided), whole numbers up to and past
    /// 2^53, and the trace's time column `k / 1000`.
    fn edge_values() -> Vec<f64> {
        let mut v = vec![
            0.0,
            -0.0,
            f64::NAN,
            -f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MIN_POSITIVE,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            f64::from_bits(1),
            f64::from_bits(0x000F_FFFF_FFFF_FFFF),
            1e-7,
            1.5e-7,
            1e21,
            2e20,
            0.1 + 0.2,
            1.0 / 3.0,
            9_007_199_254_740_992.0,
            9_007_199_254_740_993.0,
            5.444310685350916e14,
        ];
        for k in -324..=308 {
            let p: f64 = format!("1e{k}").parse().expect("a power of ten");
            v.extend([
                p,
                p.next_up(),
                p.next_down(),
                5.0 * p,
                9.999_999_999_999_999 * p,
            ]);
        }
        for k in -1074..=1023 {
            let p = 2f64.powi(k);
            v.extend([p, p.next_up(), p.next_down()]);
        }
        v.extend((0..=100_000).map(f64::from));
        v.extend((0..=200_000).map(|k| f64::from(k) / 1000.0));
        let negated: Vec<f64> = v.iter().map(|x| -x).collect();
        v.extend(negated);
        v
    }

    #[test]
    fn edge_values_are_written_as_std_writes_them() {
        for v in edge_values() {
            check(v);
        }
    }

    #[test]
    fn a_million_random_bit_patterns_are_written_as_std_writes_them() {
        // Uniform bits: every exponent equally likely, NaNs with payloads
        // included; and signal-sized values, uniform in (-10^k, 10^k) for the
        // decades a trace holds (k from -12 to 5).
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x5eed_f10a7);
        for i in 0..1_000_000 {
            check(f64::from_bits(rng.next_u64()));
            let unit = (rng.next_u64() >> 11) as f64 / 2f64.powi(53) * 2.0 - 1.0;
            check(unit * 10f64.powi(i % 18 - 12));
        }
    }

    #[test]
    fn ties_are_std_s_and_zmij_alone_would_round_them_otherwise() {
        // 2^-25 = 2.98023223876953125e-8 exactly: half way between two
        // 17-digit decimals.
        let tie = 2f64.powi(-25);
        assert!(may_tie(tie));
        assert_eq!(ours(tie), "2.9802322387695313e-8");
        assert_eq!(zmij::Buffer::new().format(tie), "2.9802322387695312e-8");
        // Short expansions, where every tie lives: m 2^-j (m odd) and m 2^e
        // above 2^53 with factors of 5 in m.
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(25);
        for j in 0..=30 {
            for _ in 0..20_000 {
                let bits = 1 + rng.next_u64() % 60;
                let m = (rng.next_u64() >> (64 - bits)) | 1;
                check(m as f64 * 2f64.powi(-j));
            }
        }
        for e in 0..=80 {
            for z in 0..=22u32 {
                let m = 5u64.pow(z);
                for k in 1..50u64 {
                    check((m * (2 * k + 1)) as f64 * 2f64.powi(e));
                }
            }
        }
    }

    #[test]
    fn may_tie_is_short_expansions_only() {
        // At most 18 significant digits: 0.375, 2.98023223876953125e-8,
        // 18014398509481984 (2^54), 9.765625e16 (5^20 2^10).
        for v in [0.375, 2f64.powi(-25), 2f64.powi(54), 5f64.powi(20) * 1024.0] {
            assert!(may_tie(v), "{v:e}");
        }
        // Whole numbers below 2^53, zeros, non-finite values, long expansions
        // (0.001 and 1/3 carry 53 bits; 2^60 has 19 digits; the double nearest
        // 1e23 is 99999999999999991611392).
        for v in [
            0.0,
            -0.0,
            1.0,
            120.0,
            9_007_199_254_740_991.0,
            f64::NAN,
            f64::INFINITY,
            0.001,
            1.0 / 3.0,
            2f64.powi(60),
            1e23,
            f64::MAX,
            f64::from_bits(1),
        ] {
            assert!(!may_tie(v), "{v:e}");
        }
    }

    /// A hundred million more, about half a minute:
    /// `cargo test -p azel-sim --lib trace -- --ignored`.
    #[test]
    #[ignore = "slow: a hundred million numbers"]
    fn a_hundred_million_random_bit_patterns_are_written_as_std_writes_them() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0x1e8);
        for _ in 0..100_000_000 {
            check(f64::from_bits(rng.next_u64()));
        }
    }

    proptest! {
        #[test]
        fn any_bit_pattern_is_written_as_std_writes_it(bits in any::<u64>()) {
            let v = f64::from_bits(bits);
            prop_assert_eq!(ours(v), std_number(v));
        }

        #[test]
        fn any_float_is_written_as_std_writes_it(v in any::<f64>()) {
            prop_assert_eq!(ours(v), std_number(v));
        }

        #[test]
        fn signal_sized_values_are_written_as_std_writes_them(v in -1e3f64..1e3) {
            prop_assert_eq!(ours(v), std_number(v));
        }
    }

    #[test]
    fn the_file_is_std_numbers_joined_by_commas() {
        // Rows of edge and random values, past several 64 KiB blocks.
        let columns = vec!["t_s", "a", "b", "c", "d"];
        let mut values = edge_values();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        values.extend((0..50_000).map(|_| f64::from_bits(rng.next_u64())));
        let rows = values.len() / columns.len();
        let mut trace = Trace::with_capacity(columns.clone(), rows);
        for row in values.chunks_exact(columns.len()) {
            trace.push(row);
        }
        let mut want = columns.join(",");
        want.push('\n');
        for row in values.chunks_exact(columns.len()) {
            let line: Vec<String> = row.iter().map(|&v| std_number(v)).collect();
            want.push_str(&line.join(","));
            want.push('\n');
        }
        let mut got = Vec::new();
        trace.write_csv(&mut got).expect("writes");
        assert!(got.len() > 4 * BLOCK_BYTES, "{} bytes", got.len());
        assert!(got == want.as_bytes(), "the file differs from std's rows");
    }

    #[test]
    fn a_trace_without_columns_or_rows_is_its_header() {
        let mut got = Vec::new();
        Trace::with_capacity(vec!["t_s", "az_rad"], 0)
            .write_csv(&mut got)
            .expect("writes");
        assert_eq!(got, b"t_s,az_rad\n");
        let mut got = Vec::new();
        Trace::with_capacity(Vec::new(), 0)
            .write_csv(&mut got)
            .expect("writes");
        assert_eq!(got, b"\n");
    }
}
