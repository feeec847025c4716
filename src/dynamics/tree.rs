//! Floating-base tree dynamics in spatial algebra (see the module docs of `dynamics`); filled next.
