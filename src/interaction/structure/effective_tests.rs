use super::*;

/// The LU branch solves an unsymmetric system that needs pivoting, and the Cholesky branch a
/// symmetric one: residuals at round-off.
#[test]
fn effective_solves_both_kinds() {
    let n = 7;
    let a = Mat::<f64>::from_fn(n, n, |i, j| {
        let x = ((i * 7 + j * 3) % 11) as f64 - 5.0;
        if i == j { x * 0.01 } else { x }
    });
    let b = Mat::<f64>::from_fn(n, 2, |i, j| (i + 2 * j) as f64 - 3.0);
    let residual = |m: &Mat<f64>, symmetric: bool| {
        let mut scratch = vec![0.0; n];
        let mut x = b.clone();
        Effective::new(m.clone(), symmetric)
            .unwrap()
            .solve(x.as_mut(), &mut scratch);
        let r = m * &x - &b;
        r.col_iter()
            .flat_map(|c| c.iter().copied())
            .fold(0.0f64, |w, v| w.max(v.abs()))
    };
    let lu = residual(&a, false);
    assert!(lu < 1e-10, "LU residual {lu}");
    let spd = a.transpose() * &a + Mat::<f64>::identity(n, n);
    let ch = residual(&spd, true);
    assert!(ch < 1e-9, "Cholesky residual {ch}");
}
