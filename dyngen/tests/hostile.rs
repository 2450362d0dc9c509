// Exponents of a symbol are bounded in every value (64), so the model's products stay below
// the monomial's exponent limit (an assertion at 256) on the largest values accepted.
#[test]
fn high_powers_in_values_do_not_overflow_the_model() {
    let extra = "  x: ~\n";
    let text = arm("\"x^64\"", "\"x^64\"", "\"x^64\"", "", extra).replace(
        "inertia: [0.1, 0.1, 0.1",
        "inertia: [\"x^64\", \"x^64\", \"x^64\"",
    );
    let r = load(&text).expect("loads");
    no_panic("model", Duration::from_secs(60), || Model::new(&r));
    no_panic("generate", Duration::from_secs(60), || {
        let _ = codegen::generate(&r, &Options::default());
    });
    // Two links: products of the first link's lengths with the second's.
    let two = text.replace(
        "links:\n",
        "links:\n  - {joint: revolute, a: \"x^64\", alpha: \"pi/2\", d: \"x^64\", theta: 0, mass: \"x^64\", com: [\"x^64\", \"x^64\", 0], inertia: [\"x^64\", \"x^64\", \"x^64\", 0, 0, 0]}\n",
    );
    let r = load(&two).expect("loads");
    no_panic("model", Duration::from_secs(60), || Model::new(&r));
}
