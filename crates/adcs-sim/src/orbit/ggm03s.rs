//! The vendored GGM03S gravity model (`data/GGM03S_deg20.txt`, see `data/README.md`): fully normalized
//! C̄nm, S̄nm to degree and order 20, parsed once from the text embedded with `include_str!`.

use std::sync::OnceLock;

/// Maximum degree vendored.
pub const GGM03S_MAX_DEGREE: usize = 20;

/// The embedded coefficient file.
const GGM03S_TEXT: &str = include_str!("../../data/GGM03S_deg20.txt");

/// Fully normalized coefficients of a gravity model, `c[n][m]`, `s[n][m]` for n, m ≤ 20.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalizedCoefficients {
    /// Reference radius (m).
    pub r_ref_m: f64,
    /// GM (m³/s²).
    pub mu_m3_s2: f64,
    /// C̄nm.
    pub c: [[f64; GGM03S_MAX_DEGREE + 1]; GGM03S_MAX_DEGREE + 1],
    /// S̄nm.
    pub s: [[f64; GGM03S_MAX_DEGREE + 1]; GGM03S_MAX_DEGREE + 1],
}

/// Parse the GGM03S text format (header `R, GM, ...`, then `n, m, C, S, σC, σS` lines). Lines with n or
/// m beyond 20 are ignored. Returns an error naming the line on malformed input.
///
/// ```
/// use adcs_sim::orbit::ggm03s::parse;
/// let c = parse("6378136.3, 3.986004415E+14, 7.29e-5, 2, 2\n 2, 0, -4.8E-04, 0.0, 0, 0\n").unwrap();
/// assert_eq!(c.c[2][0], -4.8e-4);
/// assert!(parse("x\n").is_err());
/// ```
pub fn parse(text: &str) -> Result<NormalizedCoefficients, String> {
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or("empty gravity file")?;
    let head: Vec<f64> = header
        .split(',')
        .take(2)
        .map(|t| t.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("line 1: header: {e}"))?;
    if head.len() < 2 {
        return Err("line 1: header needs R and GM".into());
    }
    let mut out = NormalizedCoefficients {
        r_ref_m: head[0],
        mu_m3_s2: head[1],
        c: [[0.0; GGM03S_MAX_DEGREE + 1]; GGM03S_MAX_DEGREE + 1],
        s: [[0.0; GGM03S_MAX_DEGREE + 1]; GGM03S_MAX_DEGREE + 1],
    };
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() < 4 {
            return Err(format!("line {}: expected n, m, C, S", i + 1));
        }
        let n: usize = f[0]
            .parse()
            .map_err(|e| format!("line {}: n: {e}", i + 1))?;
        let m: usize = f[1]
            .parse()
            .map_err(|e| format!("line {}: m: {e}", i + 1))?;
        let c: f64 = f[2]
            .parse()
            .map_err(|e| format!("line {}: C: {e}", i + 1))?;
        let s: f64 = f[3]
            .parse()
            .map_err(|e| format!("line {}: S: {e}", i + 1))?;
        if m > n {
            return Err(format!("line {}: m > n", i + 1));
        }
        if n <= GGM03S_MAX_DEGREE {
            out.c[n][m] = c;
            out.s[n][m] = s;
        }
    }
    Ok(out)
}

/// The GGM03S coefficients (parsed on first use).
///
/// ```
/// use adcs_sim::orbit::ggm03s::ggm03s;
/// let g = ggm03s();
/// assert_eq!(g.c[2][0], -4.841692638330e-4);
/// assert_eq!(g.r_ref_m, 6378136.3);
/// ```
pub fn ggm03s() -> &'static NormalizedCoefficients {
    static CELL: OnceLock<NormalizedCoefficients> = OnceLock::new();
    CELL.get_or_init(|| match parse(GGM03S_TEXT) {
        Ok(c) => c,
        // The embedded file is fixed at compile time and checked by a unit test.
        Err(e) => unreachable!("embedded GGM03S file is malformed: {e}"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_file_parses_with_expected_values() {
        let g = parse(GGM03S_TEXT).unwrap();
        assert_eq!(g.mu_m3_s2, 3.986_004_415e14);
        assert_eq!(g.c[0][0], 1.0);
        // Spot values copied from the file's rows (2,2), (3,1), (20,20) by eye.
        assert_eq!(g.c[2][2], 2.439_350_113_369e-6);
        assert_eq!(g.s[2][2], -1.400_296_540_441e-6);
        assert_eq!(g.c[3][1], 2.030_466_388_182e-6);
        assert!(g.c[20][20] != 0.0);
        // J2 = −√5 C̄20 = 1.0826e-3.
        assert!((-(5f64.sqrt()) * g.c[2][0] - crate::orbit::J2).abs() < 1e-15);
    }
}
