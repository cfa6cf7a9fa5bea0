//! Reading and writing recordings (`axlebox::io`). The reader fixtures are
//! in `fixtures/` beside this file (its README says what each holds).

mod common;

mod fuzz;
mod read_mat;
mod read_text;
mod read_wav;
mod recordings;
mod sinks;
