// A misspelt key in a link (`mas` for `mass`).
dyngen_macros::dynamics!("ui/unknown_key.yaml");

fn main() {}
