//! `study`: the command's Request -> Report (see [`crate::api`]). To be filled.
