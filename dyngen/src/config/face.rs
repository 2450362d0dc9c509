//! How a setting is written on each face of dyngen, so that a diagnostic names the setting
//! the way its reader gives it: `--lock j=0` on the command line, `lock = "j=0"` in
//! `dynamics!`, `.lock("j", "0")` on a [`crate::Config`]. The library's messages never spell
//! a command-line flag unless the settings came from the command line.

/// Where the settings of a run come from (see [`crate::Config::face`]).
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Face {
    /// The Rust API: [`crate::Config`] (messages spell its setter, whose name is the
    /// setting's).
    #[default]
    Library,
    /// The `dyngen` command line.
    Cli,
    /// The `dynamics!` macro.
    Macro,
    /// The Python package (`dyngen.Model(path, tip=…, lock={…}, params={…})`).
    Python,
}

/// A setting with its value, as a message spells it (placeholders such as `LINK` or
/// `JOINT=VALUE` where a message shows the form).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub(crate) enum Spell<'a> {
    /// The URDF link the chain ends at.
    Tip(&'a str),
    /// The URDF link the chain starts at.
    Root(&'a str),
    /// A joint locked at a position: `(joint, value)`.
    Lock(&'a str, &'a str),
    /// A parameter given a value: `(name, value)`.
    Set(&'a str, &'a str),
    /// The gravity vector, `gx, gy, gz`.
    Gravity(&'a str),
    /// The generated module's name.
    Module(&'a str),
    /// The scalar type of the generated code.
    Scalar(&'a str),
    /// Fused multiply-adds in the generated code.
    Fma,
    /// sin/cos through libm in the generated code.
    Libm,
    /// `impl dyngen_rt::Model` in the generated code.
    Runtime,
    /// A free-flying root body.
    Floating,
    /// Named frames.
    Frames,
    /// Point contacts.
    Contacts,
    /// The language of the generated code.
    Lang(&'a str),
}

impl Face {
    /// `s` as this face writes it, in backquotes.
    pub(crate) fn spell(self, s: Spell<'_>) -> String {
        use Spell as S;
        let text = match (self, s) {
            (Face::Cli, S::Tip(l)) => format!("--tip {l}"),
            (Face::Cli, S::Root(l)) => format!("--root {l}"),
            (Face::Cli, S::Lock(j, v)) => format!("--lock {j}={v}"),
            (Face::Cli, S::Set(n, v)) => format!("--set {n}={v}"),
            (Face::Cli, S::Gravity(g)) => format!("--gravity {}", g.replace(' ', "")),
            (Face::Cli, S::Module(m)) => format!("--module {m}"),
            (Face::Cli, S::Scalar(t)) => format!("--scalar {t}"),
            (Face::Cli, S::Fma) => "--fma".to_string(),
            (Face::Cli, S::Libm) => "--libm".to_string(),
            (Face::Cli, S::Runtime) => "--runtime".to_string(),
            (Face::Cli, S::Floating) => "--floating".to_string(),
            (Face::Cli, S::Frames) => "--frames LINK,…".to_string(),
            (Face::Cli, S::Contacts) => "--contacts LINK,…".to_string(),
            (Face::Cli, S::Lang(l)) => format!("--lang {l}"),
            (Face::Macro, S::Lang(l)) => format!("lang = {l}"),
            (Face::Library, S::Lang(l)) => format!("Config::lang(Lang::{})", lang_variant(l)),
            (Face::Macro, S::Tip(l)) => format!("tip = \"{l}\""),
            (Face::Macro, S::Root(l)) => format!("root = \"{l}\""),
            (Face::Macro, S::Lock(j, v)) => format!("lock = \"{j}={v}\""),
            (Face::Macro, S::Set(n, v)) => format!("{n}: {v}` in the description's `params:"),
            (Face::Macro, S::Gravity(g)) => format!("gravity = \"[{g}]\""),
            (Face::Macro, S::Module(m)) => format!("module = {m}"),
            (Face::Macro, S::Scalar(t)) => format!("scalar = {t}"),
            (Face::Macro, S::Fma) => "fma = true".to_string(),
            (Face::Macro, S::Libm) => "math = libm".to_string(),
            (Face::Macro, S::Runtime) => "runtime = true".to_string(),
            (Face::Macro, S::Floating) => "floating = true".to_string(),
            (Face::Macro, S::Frames) => "frames = \"LINK, …\"".to_string(),
            (Face::Macro, S::Contacts) => "contacts = \"LINK, …\"".to_string(),
            (Face::Library, S::Tip(l)) => format!("Config::tip(\"{l}\")"),
            (Face::Library, S::Root(l)) => format!("Config::root(\"{l}\")"),
            (Face::Library, S::Lock(j, v)) => format!("Config::lock(\"{j}\", \"{v}\")"),
            (Face::Library, S::Set(n, v)) => format!("Config::value(\"{n}\", \"{v}\")"),
            (Face::Library, S::Gravity(g)) => format!("Config::gravity([{g}])"),
            (Face::Library, S::Module(m)) => format!("Config::module(\"{m}\")"),
            (Face::Library, S::Scalar(t)) => {
                format!("Config::scalar(Scalar::{})", scalar_variant(t))
            }
            (Face::Library, S::Fma) => "Config::fma(true)".to_string(),
            (Face::Library, S::Libm) => "Config::math(Math::Libm)".to_string(),
            (Face::Library, S::Runtime) => "Config::runtime(true)".to_string(),
            (Face::Library, S::Floating) => "Config::floating(true)".to_string(),
            (Face::Library, S::Frames) => "Config::frame(\"LINK\")".to_string(),
            (Face::Library, S::Contacts) => "Config::contact(\"LINK\")".to_string(),
            (Face::Python, S::Tip(l)) => format!("tip=\"{l}\""),
            (Face::Python, S::Root(l)) => format!("root=\"{l}\""),
            (Face::Python, S::Lock(j, v)) => format!("lock={{\"{j}\": {v}}}"),
            (Face::Python, S::Set(n, v)) => format!("params={{\"{n}\": {v}}}"),
            (Face::Python, S::Gravity(g)) => format!("gravity=[{g}]"),
            (Face::Python, S::Module(m)) => format!("module=\"{m}\""),
            (Face::Python, S::Lang(l)) => format!("lang=\"{l}\""),
            (Face::Python, S::Scalar(t)) => format!("scalar=\"{t}\""),
            (Face::Python, S::Fma) => "fma=True".to_string(),
            (Face::Python, S::Libm) => "math=\"libm\"".to_string(),
            (Face::Python, S::Runtime) => "runtime=True".to_string(),
            (Face::Python, S::Floating) => "floating=True".to_string(),
            (Face::Python, S::Frames) => "frames=[\"LINK\", …]".to_string(),
            (Face::Python, S::Contacts) => "contacts=[\"LINK\", …]".to_string(),
        };
        format!("`{text}`")
    }

    /// The diagnostic for a value given to a parameter (`name = text`) that does not parse
    /// (`why`), located at the setting; `hint` is followed by an example setting of `g`.
    pub(crate) fn unparsed_value(
        self,
        name: &str,
        text: &str,
        why: &str,
        hint: &str,
    ) -> crate::Diagnostic {
        let s = Spell::Set(name, text);
        crate::Diagnostic::file(
            self.origin(s),
            format!("{}: `{text}` is not a number ({why})", self.spell(s)),
        )
        .with_hint(format!(
            "{hint}, e.g. {}",
            self.spell(Spell::Set("g", "9.81"))
        ))
    }

    /// Where a setting's value comes from, as the location of a diagnostic about it
    /// (`--lock` on the command line, the setting `lock` of the macro).
    pub(crate) fn origin(self, s: Spell<'_>) -> String {
        let key = match s {
            Spell::Tip(_) => "tip",
            Spell::Root(_) => "root",
            Spell::Lock(..) => "lock",
            Spell::Set(..) => "set",
            Spell::Gravity(_) => "gravity",
            Spell::Module(_) => "module",
            Spell::Scalar(_) => "scalar",
            Spell::Fma => "fma",
            Spell::Libm => "math",
            Spell::Runtime => "runtime",
            Spell::Floating => "floating",
            Spell::Frames => "frames",
            Spell::Contacts => "contacts",
            Spell::Lang(_) => "lang",
        };
        match self {
            Face::Cli => format!("--{key}"),
            Face::Macro => format!("setting `{key}`"),
            Face::Library => format!("option `{key}`"),
            Face::Python => match s {
                Spell::Set(..) => "argument `params`".to_string(),
                _ => format!("argument `{key}`"),
            },
        }
    }
}

/// `c` → `C`, `cpp` → `Cpp`: the `codegen::Lang` variant of a language's name.
fn lang_variant(l: &str) -> &'static str {
    match l {
        "c" => "C",
        "cpp" => "Cpp",
        _ => "Rust",
    }
}

/// `f64` → `F64`, `generic` → `Generic`: the `codegen::Scalar` variant of a scalar's name.
fn scalar_variant(t: &str) -> String {
    let mut c = t.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::{Face, Spell};

    #[test]
    fn each_face_spells_the_setting_its_way() {
        let lock = Spell::Lock("finger", "0.04");
        assert_eq!(Face::Cli.spell(lock), "`--lock finger=0.04`");
        assert_eq!(Face::Macro.spell(lock), "`lock = \"finger=0.04\"`");
        assert_eq!(
            Face::Library.spell(lock),
            "`Config::lock(\"finger\", \"0.04\")`"
        );
        assert_eq!(
            Face::Library.spell(Spell::Scalar("generic")),
            "`Config::scalar(Scalar::Generic)`"
        );
        assert_eq!(
            Face::Cli.spell(Spell::Gravity("0, 0, -9.81")),
            "`--gravity 0,0,-9.81`"
        );
        assert_eq!(Face::Cli.origin(lock), "--lock");
        assert_eq!(Face::Macro.origin(lock), "setting `lock`");
        assert_eq!(Face::Python.spell(lock), "`lock={\"finger\": 0.04}`");
        assert_eq!(
            Face::Python.origin(Spell::Set("g", "1")),
            "argument `params`"
        );
    }
}
