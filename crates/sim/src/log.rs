//! placeholder, written by the logging helper
