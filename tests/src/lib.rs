//! Workspace-level acceptance tests live in `tests/tests/`: they drive the
//! `caster` command line in process through [`caster_cli::run`]-style calls
//! and check its documented contract against the model library. Snapshot
//! regression of the validation scenes will live here too.
