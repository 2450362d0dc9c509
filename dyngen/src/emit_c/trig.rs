//! The C twin of the Rust module's joint trig kernel.

/// The C twin of the Rust module's `sin_cos_all` (see `emit::sin_cos_all`), compiled where
/// `DYNGEN_RUST_TRIG` is defined: the same operations in the same order; the quadrant, the
/// rounded multiple n of π/2 modulo 4 (the low bits Rust reads from the shifted sum's
/// mantissa), as n − 4 floor(n/4) in doubles (floor(n/4) = round((n − 1.5)/4) for an integer
/// n, by the same shift), so that the loop has no conversion and vectorises; an angle with
/// |x| ≥ 1e5 or not finite recomputed by `sin`/`cos`.
pub(super) fn sin_cos_all(prefix: &str) -> String {
    format!(
        "#if defined(DYNGEN_RUST_TRIG)
/* The sines and cosines of x[0..k]: fdlibm's reduction by pi/2 and its kernels on
   [-pi/4, pi/4], branch-free (the Rust module's `sin_cos_all`, operation for operation);
   |x| >= 1e5 (or not finite) by sin and cos. */
static void {prefix}_sin_cos_all(const double *x, double *s, double *c, int k)
{{
    const double INV_PIO2 = 6.36619772367581382433e-01;
    const double SHIFT = 6755399441055744.0;
    const double PIO2_1 = 1.57079632673412561417e+00;
    const double PIO2_2 = 6.07710050630396597660e-11;
    const double PIO2_2T = 2.02226624879595063154e-21;
    const double S1 = -1.66666666666666324348e-01;
    const double S2 = 8.33333333332248946124e-03;
    const double S3 = -1.98412698298579493134e-04;
    const double S4 = 2.75573137070700676789e-06;
    const double S5 = -2.50507602534068634195e-08;
    const double S6 = 1.58969099521155010221e-10;
    const double C1 = 4.16666666666666019037e-02;
    const double C2 = -1.38888888888741095749e-03;
    const double C3 = 2.48015872894767294178e-05;
    const double C4 = -2.75573143513906633035e-07;
    const double C5 = 2.08757232129817482790e-09;
    const double C6 = -1.13596475577881948265e-11;
    int i;
    for (i = 0; i < k; ++i) {{
        const double sh = x[i] * INV_PIO2 + SHIFT;
        const double n = sh - SHIFT;
        const double fl = ((n - 1.5) * 0.25 + SHIFT) - SHIFT;
        const double quadrant = n - 4.0 * fl;
        const double r1 = x[i] - n * PIO2_1;
        const double w1 = n * PIO2_2;
        const double r2 = r1 - w1;
        const double w2 = n * PIO2_2T - ((r1 - r2) - w1);
        const double e0 = r2 - w2;
        const double e1 = (r2 - e0) - w2;
        const double z = e0 * e0;
        const double v = z * e0;
        const double rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
        const double ks = e0 - ((z * (0.5 * e1 - v * rs) - e1) - v * S1);
        const double rc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
        const double hz = 0.5 * z;
        const double w = 1.0 - hz;
        const double kc = w + (((1.0 - w) - hz) + (z * rc - e0 * e1));
        const int even = quadrant == 0.0 || quadrant == 2.0;
        const double a = even ? ks : kc;
        const double b = even ? kc : ks;
        s[i] = quadrant < 2.0 ? a : -a;
        c[i] = quadrant == 0.0 || quadrant == 3.0 ? b : -b;
    }}
    for (i = 0; i < k; ++i) {{
        if (!(x[i] > -1e5 && x[i] < 1e5)) {{
            s[i] = sin(x[i]);
            c[i] = cos(x[i]);
        }}
    }}
}}
#endif

"
    )
}
