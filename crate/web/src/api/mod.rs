//! The JavaScript surface (`spec/js-api.md`): `pumaModel`, and the conversions at the boundary.
//!
//! Every value from JavaScript is read and checked here; a failure becomes one JS `Error` whose message
//! starts with the function's name and names the argument and what was allowed.

pub mod convert;
pub mod grading;
pub mod lab;
pub mod model;
pub mod settings;
pub mod state;
pub mod student;
