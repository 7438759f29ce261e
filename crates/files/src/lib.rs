//! Files of sidenotch: inputs are regular files read through a bounded reader
//! ([`read_text`]), outputs are written as one transaction per command ([`Outputs`]), and
//! user input in messages is shortened to 80 characters ([`quoted`], [`shown`]).

mod error;
mod read;
mod shown;
mod transaction;

pub use error::FileError;
pub use read::{read_bytes, read_text};
pub use shown::{
    MAX_ECHO_CHARS, escape_bounded, is_unsafe, quote_input, quoted, short_number, shown,
};
pub use transaction::{Family, MAX_FOLDER_ENTRIES, Outputs};
