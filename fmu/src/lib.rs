//! The FMI layer (filled by issue 5): the only unsafe code of the workspace.
