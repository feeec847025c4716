//! Variable declarations: the one place each FMU variable is written down. The XML, the value-reference
//! dispatch and the GUID / instantiationToken all derive from a [`ModelInfo`].
//!
//! A model declares its variables once, with [`declare_variables!`]: a struct of typed handles ([`Real`],
//! [`Int`], [`Bool`], [`Array`] of them), each field with the [`Declare`] call that makes it. The handle carries
//! the value reference, the slot in [`Values`] and the name, so the model reads and writes its values, and SSP,
//! the CLI and tests name its variables, through the handle (`vars.torque_ratio.name(0)` is `torque_ratio[1]`);
//! no name is spelled twice.

/// Type of a variable (FMI 2 name / FMI 3 name).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum VarType {
    /// `Real` / `Float64`.
    Real,
    /// `Integer` / `Int32`.
    Integer,
    /// `Boolean`.
    Boolean,
}

impl VarType {
    /// Name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
        }
    }
}

/// FMI causality.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

impl Causality {
    /// The attribute value of both standards.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
            Causality::Independent => "independent",
        }
    }
}

/// FMI variability.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

impl Variability {
    /// The attribute value of both standards.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// FMI `initial` attribute.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

impl Initial {
    /// The attribute value of both standards.
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One FMU variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// Name as the host shows it (`q_L1`, `shoulder_L.force.x`).
    pub name: String,
    /// Value reference; unique over all variables of the model (FMI 3 requires it), dense from 0.
    pub vr: u32,
    /// Type.
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` leaves the attribute out (the standard's default applies).
    pub initial: Option<Initial>,
    /// Unit name (one of [`ModelInfo::units`]); reals only.
    pub unit: Option<&'static str>,
    /// Display unit of that unit (deg for angles, mm for deflections).
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    /// What the variable is, with its frame where it is a vector component.
    pub description: String,
    /// Start value (integers and booleans stored as f64: 0/1).
    pub start: Option<f64>,
    /// For outputs: the value references of the inputs it depends on directly at the same instant
    /// (`Some(vec![])` = no direct feedthrough).
    pub depends_on: Option<Vec<u32>>,
    /// Index into the value vector of its type (filled by [`ModelInfo::new`]).
    pub index: usize,
    /// FMI 3: the array variable this one is an element of (FMI 2 declares every element as a scalar).
    pub array: Option<ArrayPart>,
    /// The declared min/max is checked where the model uses the value (a doStep with a value beyond it is
    /// discarded with a message naming value and limit), not when it is set.
    pub range_checked_at_step: bool,
}

/// One dependency of an FMI 3 output (fmi3GetVariableDependencies): element of the output, independent variable,
/// element of the independent (elements 1-based, 0 for a scalar).
pub type Fmi3Dependency = (usize, u32, usize);

/// Membership of a variable in an FMI 3 array: the array's name and description, this element's 0-based
/// position and the array's length. The elements of an array have consecutive value references; the array's
/// FMI 3 value reference is that of its first element.
#[derive(Clone, Debug, PartialEq)]
pub struct ArrayPart {
    pub name: String,
    pub description: String,
    pub element: usize,
    pub len: usize,
}

/// One display unit of a unit.
#[derive(Clone, Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
}

/// A unit: SI base-unit exponents and display units.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    /// Exponents of kg, m, s, rad.
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    pub display: Vec<DisplayUnit>,
}

/// The units the FMUs use (a description lists only those its variables use).
pub fn standard_units() -> Vec<UnitDef> {
    let u = |name, kg, m, s, rad, display: Vec<DisplayUnit>| UnitDef {
        name,
        kg,
        m,
        s,
        rad,
        display,
    };
    let d = |name, factor| DisplayUnit { name, factor };
    let deg = std::f64::consts::PI / 180.0;
    vec![
        u("s", 0, 0, 1, 0, vec![]),
        u("m", 0, 1, 0, 0, vec![d("mm", 1e-3)]),
        u("m/s", 0, 1, -1, 0, vec![]),
        u("m/s2", 0, 1, -2, 0, vec![]),
        u("rad", 0, 0, 0, 1, vec![d("deg", deg)]),
        u("rad/s", 0, 0, -1, 1, vec![d("deg/s", deg)]),
        u("rad/s2", 0, 0, -2, 1, vec![d("deg/s2", deg)]),
        u("kg", 1, 0, 0, 0, vec![]),
        u("kg.m2", 1, 2, 0, 0, vec![]),
        u("N", 1, 1, -2, 0, vec![]),
        u("N.m", 1, 2, -2, 0, vec![d("N.mm", 1e-3)]),
        u("m/N", -1, 0, 2, 0, vec![d("mm/N", 1e-3)]),
        u("N.m/rad", 1, 2, -2, -1, vec![]),
        u("N.m.s/rad", 1, 2, -1, -1, vec![]),
        u("N/m", 1, 0, -2, 0, vec![]),
        u("N.s/m", 1, 0, -1, 0, vec![]),
        u("1", 0, 0, 0, 0, vec![]),
        u("pulse", 0, 0, 0, 0, vec![]),
        u("pulse/rev", 0, 0, 0, 0, vec![]),
    ]
}

/// A declared log category.
#[derive(Clone, Debug, PartialEq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// The log categories every FMU declares and honours.
pub fn standard_log_categories() -> Vec<LogCategory> {
    vec![
        LogCategory {
            name: "logStatusError",
            description: "Errors: misuse of the API, invalid values, failed initialisation",
        },
        LogCategory {
            name: "logStatusWarning",
            description: "Warnings: questionable values that the FMU accepts",
        },
        LogCategory {
            name: "logStatusDiscard",
            description: "Steps that could not complete (Discard)",
        },
        LogCategory {
            name: "logStatusFatal",
            description: "Fatal errors: internal failures (caught panics)",
        },
        LogCategory {
            name: "logCalls",
            description: "Every FMI function call with its arguments",
        },
        LogCategory {
            name: "logEvents",
            description: "Initialisation and step diagnostics (sub-step count)",
        },
    ]
}

/// Default experiment of a model.
#[derive(Clone, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub tolerance: f64,
    pub step_size: f64,
}

/// Everything a modelDescription.xml says about one model, independent of the FMI version.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelName` and `modelIdentifier` (the binary's file name).
    pub model_name: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub variables: Vec<Variable>,
    pub units: Vec<UnitDef>,
    pub log_categories: Vec<LogCategory>,
    pub default_experiment: DefaultExperiment,
    /// Name of the data file (TOML) in `resources/` the model reads at instantiation; `None`: it reads none.
    pub resource_file: Option<&'static str>,
    /// `(type, index)` of each value reference.
    lookup: Vec<(VarType, usize)>,
    /// Number of variables of each type: Real, Integer, Boolean.
    pub counts: [usize; 3],
    /// FMI 3 length of each value reference: 1 for a scalar, N for the first element of an array, 0 for the
    /// other elements of an array (they have no FMI 3 value reference).
    fmi3_len: Vec<u32>,
}

impl ModelInfo {
    /// Builds the info and numbers the variables (value references must be dense from 0 in order).
    ///
    /// # Panics
    /// On non-dense value references or duplicate names: a contract violation of the adapter.
    pub fn new(
        model_name: &'static str,
        description: &'static str,
        version: &'static str,
        mut variables: Vec<Variable>,
        default_experiment: DefaultExperiment,
        resource_file: Option<&'static str>,
    ) -> Self {
        let mut counts = [0usize; 3];
        let mut lookup = Vec::with_capacity(variables.len());
        let mut names = std::collections::HashSet::new();
        for (i, v) in variables.iter_mut().enumerate() {
            assert_eq!(
                v.vr as usize, i,
                "value references must be dense: {} has vr {}, expected {i}",
                v.name, v.vr
            );
            assert!(
                names.insert(v.name.clone()),
                "duplicate variable name {}",
                v.name
            );
            let k = type_slot(v.ty);
            v.index = counts[k];
            counts[k] += 1;
            lookup.push((v.ty, v.index));
        }
        let fmi3_len = variables
            .iter()
            .map(|v| match &v.array {
                None => 1,
                Some(a) if a.element == 0 => a.len as u32,
                Some(_) => 0,
            })
            .collect();
        ModelInfo {
            model_name,
            description,
            version,
            variables,
            units: standard_units(),
            log_categories: standard_log_categories(),
            default_experiment,
            resource_file,
            lookup,
            counts,
            fmi3_len,
        }
    }

    /// FMI 3: the number of values of value reference `vr` (1 for a scalar, N for an array); `None` for an
    /// unknown value reference or an array element after the first (no FMI 3 variable).
    pub fn fmi3_len(&self, vr: u32) -> Option<usize> {
        match self.fmi3_len.get(vr as usize) {
            None | Some(0) => None,
            Some(n) => Some(*n as usize),
        }
    }

    /// FMI 3: the variable of value reference `vr` and its element index (1-based, 0 for a scalar), i.e. the
    /// array a flat element belongs to.
    pub fn fmi3_element(&self, vr: u32) -> (u32, usize) {
        match self.var(vr).and_then(|v| v.array.as_ref()) {
            Some(a) => (vr - a.element as u32, a.element + 1),
            None => (vr, 0),
        }
    }

    /// FMI 3 fmi3GetVariableDependencies of output `vr` (an FMI 3 value reference): `(element of the output,
    /// independent variable, element of it)` (elements 1-based, 0 for a scalar); `None`: no dependency
    /// information.
    pub fn fmi3_dependencies(&self, vr: u32) -> Option<Vec<Fmi3Dependency>> {
        let n = self.fmi3_len(vr)?;
        let first = self.var(vr)?;
        first.depends_on.as_ref()?;
        let mut out = Vec::new();
        for e in 0..n {
            let v = self.var(vr + e as u32)?;
            let element = if v.array.is_some() { e + 1 } else { 0 };
            for d in v.depends_on.iter().flatten() {
                let (ind, ie) = self.fmi3_element(*d);
                out.push((element, ind, ie));
            }
        }
        Some(out)
    }

    /// The variable of a value reference.
    pub fn var(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    /// `(type, index)` of a value reference.
    pub fn slot(&self, vr: u32) -> Option<(VarType, usize)> {
        self.lookup.get(vr as usize).copied()
    }

    /// Largest declared value reference.
    pub fn max_vr(&self) -> u32 {
        self.variables.len().saturating_sub(1) as u32
    }

    /// Value reference of a variable by name.
    pub fn vr_of(&self, name: &str) -> Option<u32> {
        self.variables.iter().find(|v| v.name == name).map(|v| v.vr)
    }
}

/// Slot of a type in `[Real, Integer, Boolean]` arrays.
pub fn type_slot(ty: VarType) -> usize {
    match ty {
        VarType::Real => 0,
        VarType::Integer => 1,
        VarType::Boolean => 2,
    }
}

/// Values of all variables of one instance, by type, indexed by [`Variable::index`].
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub reals: Vec<f64>,
    pub ints: Vec<i32>,
    pub bools: Vec<bool>,
}

impl Values {
    /// Start values of the declarations (variables without a start value are 0 / false).
    pub fn from_starts(info: &ModelInfo) -> Self {
        let mut v = Values {
            reals: vec![0.0; info.counts[0]],
            ints: vec![0; info.counts[1]],
            bools: vec![false; info.counts[2]],
        };
        for var in &info.variables {
            let s = var.start.unwrap_or(0.0);
            match var.ty {
                VarType::Real => v.reals[var.index] = s,
                VarType::Integer => v.ints[var.index] = s as i32,
                VarType::Boolean => v.bools[var.index] = s != 0.0,
            }
        }
        v
    }
}

// ---------------------------------------------------------------- typed handles

/// A declared scalar variable: what every handle gives (value reference and name).
pub trait Scalar {
    /// Value reference.
    fn vr(&self) -> u32;
    /// Name as the host shows it.
    fn name(&self) -> &str;
}

/// The value-reference view of a handle (plain `u32`s, arrays of them), for hosts written in Rust.
pub trait Handle {
    /// `u32` for a scalar, `[u32; N]` for an [`Array`].
    type Vrs: Copy + std::fmt::Debug;
    /// The value references of the handle.
    fn vrs(&self) -> Self::Vrs;
}

macro_rules! scalar_handle {
    ($(#[$m:meta])* $name:ident, $t:ty, $slot:ident) => {
        $(#[$m])*
        #[derive(Clone, Debug, PartialEq, Eq)]
        pub struct $name {
            vr: u32,
            index: usize,
            name: String,
        }

        impl $name {
            /// Value reference.
            pub fn vr(&self) -> u32 {
                self.vr
            }
            /// Name as the host shows it.
            pub fn name(&self) -> &str {
                &self.name
            }
            /// The current value in `values`.
            pub fn get(&self, values: &Values) -> $t {
                values.$slot[self.index]
            }
            /// Writes the value into `values`.
            pub fn set(&self, values: &mut Values, x: $t) {
                values.$slot[self.index] = x;
            }
        }

        impl Scalar for $name {
            fn vr(&self) -> u32 {
                self.vr
            }
            fn name(&self) -> &str {
                &self.name
            }
        }

        impl Handle for $name {
            type Vrs = u32;
            fn vrs(&self) -> u32 {
                self.vr
            }
        }
    };
}

scalar_handle!(
    /// A declared real variable: value reference, slot in [`Values::reals`], name.
    Real, f64, reals
);
scalar_handle!(
    /// A declared integer variable: value reference, slot in [`Values::ints`], name.
    Int, i32, ints
);
scalar_handle!(
    /// A declared boolean variable: value reference, slot in [`Values::bools`], name.
    Bool, bool, bools
);

/// `N` handles declared together: the components of a vector, the joints of a chain, the two sides.
#[derive(Clone, Debug, PartialEq)]
pub struct Array<H, const N: usize>([H; N]);

/// `N` real variables.
pub type Reals<const N: usize> = Array<Real, N>;

impl<H, const N: usize> Array<H, N> {
    /// Element `i` is `f(i)` (0-based), declared in that order.
    pub fn from_fn(f: impl FnMut(usize) -> H) -> Self {
        Array(std::array::from_fn(f))
    }
    /// The handles in declaration order.
    pub fn iter(&self) -> std::slice::Iter<'_, H> {
        self.0.iter()
    }
}

impl<H: Scalar, const N: usize> Array<H, N> {
    /// Value reference of element `i` (0-based).
    pub fn vr(&self, i: usize) -> u32 {
        self.0[i].vr()
    }
    /// Name of element `i` (0-based): `torque_ratio.name(0)` is `torque_ratio[1]`.
    pub fn name(&self, i: usize) -> &str {
        self.0[i].name()
    }
    /// The value references in declaration order.
    pub fn vrs(&self) -> [u32; N] {
        std::array::from_fn(|i| self.0[i].vr())
    }
}

impl<const N: usize> Array<Real, N> {
    /// The current values in `values`.
    pub fn get(&self, values: &Values) -> [f64; N] {
        std::array::from_fn(|i| self.0[i].get(values))
    }
}

impl<H, const N: usize> std::ops::Index<usize> for Array<H, N> {
    type Output = H;
    fn index(&self, i: usize) -> &H {
        &self.0[i]
    }
}

impl<'a, H, const N: usize> IntoIterator for &'a Array<H, N> {
    type Item = &'a H;
    type IntoIter = std::slice::Iter<'a, H>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl<H: Handle, const N: usize> Handle for Array<H, N> {
    type Vrs = [H::Vrs; N];
    fn vrs(&self) -> Self::Vrs {
        std::array::from_fn(|i| self.0[i].vrs())
    }
}

/// The variables of one model as a struct of handles, declared once per process by [`declare_variables!`].
pub trait VarSet: Sized + Send + Sync + 'static {
    /// The same struct with plain value references (`u32`, `[u32; N]`) in place of the handles.
    type Vrs: Copy + std::fmt::Debug;
    /// Declares every variable, in value-reference order, after `time` (vr 0).
    fn declare(d: &mut Declare) -> Self;
    /// The value-reference view.
    fn vrs(&self) -> Self::Vrs;
    /// The declarations and the handles, made once per process.
    fn declared() -> &'static Declared<Self>;
}

/// What [`VarSet::declare`] made: the variables (for [`ModelInfo`]) and the handles.
#[derive(Debug)]
pub struct Declared<V> {
    pub variables: Vec<Variable>,
    pub vars: V,
}

impl<V: VarSet> Declared<V> {
    /// Runs the declaration (what [`VarSet::declared`] caches).
    pub fn make() -> Self {
        let mut d = Declare::new();
        let vars = V::declare(&mut d);
        Declared {
            variables: d.vars,
            vars,
        }
    }
}

/// Declares the variables of a model once: a struct of handles (`$name`), the same struct of plain value
/// references (`$vrs`, for hosts written in Rust), and the declaration that fills both. Each field is written
/// once, with its handle type and the [`Declare`] call that makes it; a field's expression may use the fields
/// above it (their value references, for direct dependencies) and the declarer named in parentheses.
///
/// ```
/// use biped_cosim::cosim::vars::{Array, Real, Reals, VarSet};
/// biped_cosim::declare_variables! {
///     /// Handles of a two-mass toy model.
///     pub struct ToyVars / ToyVrs (d) {
///         /// Input force.
///         force: Real = d.input("force", "N", 0.0, (None, None), "Force on the first mass"),
///         /// Positions.
///         x: Reals<2> = Array::from_fn(|i| {
///             d.output(&format!("x[{}]", i + 1), "m", &[], &format!("Position of mass {}", i + 1))
///         }),
///     }
/// }
/// let v = ToyVars::declared();
/// assert_eq!(v.vars.x.name(1), "x[2]");
/// assert_eq!(v.vars.vrs().force, 1);
/// assert_eq!(v.variables.len(), 4); // with time
/// ```
#[macro_export]
macro_rules! declare_variables {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident / $vrs:ident ($d:ident) {
            $( $(#[$fmeta:meta])* $field:ident : $ty:ty = $init:expr ),* $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug)]
        $vis struct $name {
            $( $(#[$fmeta])* pub $field: $ty, )*
        }

        /// The value references of the variables (plain `u32`s), in the layout of the handles.
        #[derive(Debug, Clone, Copy)]
        $vis struct $vrs {
            $( $(#[$fmeta])* pub $field: <$ty as $crate::cosim::vars::Handle>::Vrs, )*
        }

        impl $crate::cosim::vars::VarSet for $name {
            type Vrs = $vrs;
            fn declare($d: &mut $crate::cosim::vars::Declare) -> Self {
                $( let $field: $ty = $init; )*
                $name { $( $field, )* }
            }
            fn vrs(&self) -> $vrs {
                $vrs { $( $field: $crate::cosim::vars::Handle::vrs(&self.$field), )* }
            }
            fn declared() -> &'static $crate::cosim::vars::Declared<Self> {
                static DECLARED: ::std::sync::OnceLock<$crate::cosim::vars::Declared<$name>> =
                    ::std::sync::OnceLock::new();
                DECLARED.get_or_init($crate::cosim::vars::Declared::make)
            }
        }
    };
}

/// Incremental declaration of variables with dense value references; every call returns the handle.
#[derive(Debug, Default)]
pub struct Declare {
    pub vars: Vec<Variable>,
    /// Variables of each type so far: Real, Integer, Boolean (the next slot of each).
    counts: [usize; 3],
}

impl Declare {
    /// Starts with the independent variable `time` (vr 0), required by FMI 3 and allowed by FMI 2.
    pub fn new() -> Self {
        let mut d = Declare::default();
        let (vr, _) = d.push(Variable {
            name: "time".into(),
            vr: 0,
            ty: VarType::Real,
            causality: Causality::Independent,
            variability: Variability::Continuous,
            initial: None,
            unit: Some("s"),
            display_unit: None,
            min: None,
            max: None,
            nominal: None,
            description: "Simulation time".into(),
            start: None,
            depends_on: None,
            index: 0,
            array: None,
            range_checked_at_step: false,
        });
        debug_assert_eq!(vr, 0);
        d
    }

    /// Appends `v` with the next value reference and the next slot of its type: (vr, slot).
    fn push(&mut self, mut v: Variable) -> (u32, usize) {
        v.vr = self.vars.len() as u32;
        let k = type_slot(v.ty);
        v.index = self.counts[k];
        self.counts[k] += 1;
        let at = (v.vr, v.index);
        self.vars.push(v);
        at
    }

    fn real(&mut self, v: Variable) -> Real {
        let name = v.name.clone();
        let (vr, index) = self.push(v);
        Real { vr, index, name }
    }

    fn int(&mut self, v: Variable) -> Int {
        let name = v.name.clone();
        let (vr, index) = self.push(v);
        Int { vr, index, name }
    }

    fn boolean(&mut self, v: Variable) -> Bool {
        let name = v.name.clone();
        let (vr, index) = self.push(v);
        Bool { vr, index, name }
    }

    /// A discrete output of type `ty`, calculated, depending directly on the inputs `depends_on`.
    fn discrete_output(ty: VarType, name: &str, depends_on: &[u32], desc: &str) -> Variable {
        let mut v = Self::base(
            name,
            ty,
            Causality::Output,
            Variability::Discrete,
            None,
            desc,
        );
        v.initial = Some(Initial::Calculated);
        v.depends_on = Some(depends_on.to_vec());
        v
    }

    fn base(
        name: &str,
        ty: VarType,
        c: Causality,
        va: Variability,
        unit: Option<&'static str>,
        desc: &str,
    ) -> Variable {
        let display_unit = match unit {
            Some("rad") => Some("deg"),
            Some("rad/s") => Some("deg/s"),
            Some("rad/s2") => Some("deg/s2"),
            _ => None,
        };
        Variable {
            name: name.into(),
            vr: 0,
            ty,
            causality: c,
            variability: va,
            initial: None,
            unit,
            display_unit,
            min: None,
            max: None,
            nominal: None,
            description: desc.into(),
            start: None,
            depends_on: None,
            index: 0,
            array: None,
            range_checked_at_step: false,
        }
    }

    /// A fixed real parameter with its start value and optional range.
    pub fn param(
        &mut self,
        name: &str,
        unit: &'static str,
        start: f64,
        range: (Option<f64>, Option<f64>),
        desc: &str,
    ) -> Real {
        let v = Self::fixed(name, VarType::Real, Some(unit), start, range, desc);
        self.real(v)
    }

    /// A fixed integer parameter.
    pub fn param_int(
        &mut self,
        name: &str,
        start: i32,
        range: (Option<f64>, Option<f64>),
        desc: &str,
    ) -> Int {
        let v = Self::fixed(name, VarType::Integer, None, start as f64, range, desc);
        self.int(v)
    }

    /// A fixed parameter of type `ty` with its exact start value and range.
    fn fixed(
        name: &str,
        ty: VarType,
        unit: Option<&'static str>,
        start: f64,
        range: (Option<f64>, Option<f64>),
        desc: &str,
    ) -> Variable {
        let mut v = Self::base(
            name,
            ty,
            Causality::Parameter,
            Variability::Fixed,
            unit,
            desc,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(start);
        (v.min, v.max) = range;
        v
    }

    /// A fixed boolean parameter.
    pub fn param_bool(&mut self, name: &str, start: bool, desc: &str) -> Bool {
        let start = if start { 1.0 } else { 0.0 };
        let v = Self::fixed(name, VarType::Boolean, None, start, (None, None), desc);
        self.boolean(v)
    }

    /// A continuous real input with its start value.
    pub fn input(
        &mut self,
        name: &str,
        unit: &'static str,
        start: f64,
        range: (Option<f64>, Option<f64>),
        desc: &str,
    ) -> Real {
        let mut v = Self::base(
            name,
            VarType::Real,
            Causality::Input,
            Variability::Continuous,
            Some(unit),
            desc,
        );
        v.start = Some(start);
        (v.min, v.max) = range;
        self.real(v)
    }

    /// A continuous real output, calculated, depending directly on the inputs `depends_on`.
    pub fn output(
        &mut self,
        name: &str,
        unit: &'static str,
        depends_on: &[u32],
        desc: &str,
    ) -> Real {
        let mut v = Self::base(
            name,
            VarType::Real,
            Causality::Output,
            Variability::Continuous,
            Some(unit),
            desc,
        );
        v.initial = Some(Initial::Calculated);
        v.depends_on = Some(depends_on.to_vec());
        self.real(v)
    }

    /// A discrete integer output (e.g. the support phase).
    pub fn output_int(&mut self, name: &str, depends_on: &[u32], desc: &str) -> Int {
        let v = Self::discrete_output(VarType::Integer, name, depends_on, desc);
        self.int(v)
    }

    /// A discrete boolean output (e.g. a feasibility flag).
    pub fn output_bool(&mut self, name: &str, depends_on: &[u32], desc: &str) -> Bool {
        let v = Self::discrete_output(VarType::Boolean, name, depends_on, desc);
        self.boolean(v)
    }

    /// Declares the handles of `a` (just declared, consecutive value references, of one type, causality,
    /// variability and unit) as the elements of the FMI 3 array `name`; FMI 2 keeps them as the scalars they
    /// are. Returns the handles.
    ///
    /// # Panics
    /// If the elements are not consecutive or differ in type, causality, variability or unit (a contract
    /// violation of the model's declaration).
    pub fn array<H: Scalar, const N: usize>(
        &mut self,
        name: &str,
        description: &str,
        a: Array<H, N>,
    ) -> Array<H, N> {
        let first = a.vr(0) as usize;
        for i in 0..N {
            assert_eq!(
                a.vr(i) as usize,
                first + i,
                "array {name}: elements must be consecutive"
            );
            let (v0, v) = (&self.vars[first], &self.vars[first + i]);
            assert!(
                v.ty == v0.ty
                    && v.causality == v0.causality
                    && v.variability == v0.variability
                    && v.unit == v0.unit,
                "array {name}: {} differs from {} in type, causality, variability or unit",
                v.name,
                v0.name
            );
        }
        for i in 0..N {
            self.vars[first + i].array = Some(ArrayPart {
                name: name.into(),
                description: description.into(),
                element: i,
                len: N,
            });
        }
        a
    }

    /// Declares that the range of a declared input is checked where the model uses it (see
    /// [`Variable::range_checked_at_step`]), and sets it; returns the handle.
    pub fn range_at_step<H: Scalar>(&mut self, handle: H, min: f64, max: f64) -> H {
        let v = &mut self.vars[handle.vr() as usize];
        (v.min, v.max) = (Some(min), Some(max));
        v.range_checked_at_step = true;
        handle
    }

    /// Sets the range of a declared variable (an output's physical bounds); returns the handle.
    pub fn range<H: Scalar>(&mut self, handle: H, min: f64, max: f64) -> H {
        let v = &mut self.vars[handle.vr() as usize];
        (v.min, v.max) = (Some(min), Some(max));
        handle
    }

    /// Sets the display unit of a declared variable (mm for deflections); returns the handle.
    pub fn display<H: Scalar>(&mut self, handle: H, display_unit: &'static str) -> H {
        self.vars[handle.vr() as usize].display_unit = Some(display_unit);
        handle
    }
}
