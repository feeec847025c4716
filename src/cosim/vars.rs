//! Variable declarations: the one place each FMU variable is written down. The XML, the value-reference
//! dispatch and the GUID / instantiationToken all derive from a [`ModelInfo`].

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

/// The units the two FMUs use.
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
        u("N", 1, 1, -2, 0, vec![]),
        u("N.m", 1, 2, -2, 0, vec![d("N.mm", 1e-3)]),
        u("m/N", -1, 0, 2, 0, vec![d("mm/N", 1e-3)]),
        u("N.m/rad", 1, 2, -2, -1, vec![]),
        u("N.m.s/rad", 1, 2, -1, -1, vec![]),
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

/// The log categories both FMUs declare and honour.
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
    /// Name of the robot TOML in `resources/`.
    pub resource_file: &'static str,
    /// `(type, index)` of each value reference.
    lookup: Vec<(VarType, usize)>,
    /// Number of variables of each type: Real, Integer, Boolean.
    pub counts: [usize; 3],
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
        resource_file: &'static str,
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
        }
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

/// Incremental declaration of variables with dense value references.
#[derive(Debug, Default)]
pub struct Declare {
    pub vars: Vec<Variable>,
}

impl Declare {
    /// Starts with the independent variable `time` (vr 0), required by FMI 3 and allowed by FMI 2.
    pub fn new() -> Self {
        let mut d = Declare { vars: Vec::new() };
        let vr = d.push(Variable {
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
        });
        debug_assert_eq!(vr, 0);
        d
    }

    fn push(&mut self, mut v: Variable) -> u32 {
        v.vr = self.vars.len() as u32;
        let vr = v.vr;
        self.vars.push(v);
        vr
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
    ) -> u32 {
        let mut v = Self::base(
            name,
            VarType::Real,
            Causality::Parameter,
            Variability::Fixed,
            Some(unit),
            desc,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(start);
        (v.min, v.max) = range;
        self.push(v)
    }

    /// A fixed integer parameter.
    pub fn param_int(
        &mut self,
        name: &str,
        start: i32,
        range: (Option<f64>, Option<f64>),
        desc: &str,
    ) -> u32 {
        let mut v = Self::base(
            name,
            VarType::Integer,
            Causality::Parameter,
            Variability::Fixed,
            None,
            desc,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(start as f64);
        (v.min, v.max) = range;
        self.push(v)
    }

    /// A fixed boolean parameter.
    pub fn param_bool(&mut self, name: &str, start: bool, desc: &str) -> u32 {
        let mut v = Self::base(
            name,
            VarType::Boolean,
            Causality::Parameter,
            Variability::Fixed,
            None,
            desc,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(if start { 1.0 } else { 0.0 });
        self.push(v)
    }

    /// A continuous real input with its start value.
    pub fn input(
        &mut self,
        name: &str,
        unit: &'static str,
        start: f64,
        range: (Option<f64>, Option<f64>),
        desc: &str,
    ) -> u32 {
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
        self.push(v)
    }

    /// A continuous real output, calculated, depending directly on the inputs `depends_on`.
    pub fn output(
        &mut self,
        name: &str,
        unit: &'static str,
        depends_on: &[u32],
        desc: &str,
    ) -> u32 {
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
        self.push(v)
    }

    /// A discrete integer output (e.g. the support phase).
    pub fn output_int(&mut self, name: &str, depends_on: &[u32], desc: &str) -> u32 {
        let mut v = Self::base(
            name,
            VarType::Integer,
            Causality::Output,
            Variability::Discrete,
            None,
            desc,
        );
        v.initial = Some(Initial::Calculated);
        v.depends_on = Some(depends_on.to_vec());
        self.push(v)
    }

    /// Sets the display unit of the last declared variable (mm for deflections).
    pub fn display(&mut self, vr: u32, display_unit: &'static str) {
        self.vars[vr as usize].display_unit = Some(display_unit);
    }

    /// Sets the unit of an integer variable for documentation (encoder counts).
    pub fn nominal(&mut self, vr: u32, nominal: f64) {
        self.vars[vr as usize].nominal = Some(nominal);
    }
}
