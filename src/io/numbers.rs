//! How numbers are written into the files the commands write: the shortest
//! decimal that reads back as the same `f64` (ryu), so that a file passed
//! from one command to the next loses nothing, and with an exponent where
//! the plain decimal would run long (`1e300`, `1.5e-7`). Whole numbers drop
//! ryu's `.0` (`0`, `-2`), the form a person would write in the cell.

/// `v` as a CSV cell.
pub fn cell(v: f64) -> String {
    let mut buffer = ryu::Buffer::new();
    let s = buffer.format(v);
    s.strip_suffix(".0").unwrap_or(s).to_string()
}

#[cfg(test)]
mod tests {
    use super::cell;

    #[test]
    fn cells_are_short_and_read_back_exactly() {
        assert_eq!(cell(1e300), "1e300");
        assert_eq!(cell(-1.5e-7), "-1.5e-7");
        assert_eq!(cell(0.1), "0.1");
        assert_eq!(cell(-0.9), "-0.9");
        assert_eq!(cell(0.0), "0");
        assert_eq!(cell(-2.0), "-2");
        assert_eq!(cell(1e16), "1e16");
        for v in [std::f64::consts::PI, 1.0 / 3.0, -2.0e-300, 123456.789e10, f64::MAX, f64::MIN_POSITIVE] {
            assert_eq!(cell(v).parse::<f64>().unwrap(), v, "{v}");
        }
    }
}
