pub mod case;
pub mod cli;
pub mod dsl;
