//! What the importer reads of an FMI 2.0 `modelDescription.xml` (FMI 2.0 §2.2): the model's name, GUID and
//! Co-Simulation model identifier, its scalar variables with their type, causality, variability, unit and start
//! value, and the default step size. Parsed with quick-xml + serde into the private serde shapes of `xml`, then
//! flattened into [`ModelDescription`]; safe Rust only.
use crate::error::HostError;
use std::path::Path;

/// One `ScalarVariable` of the description.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub ty: String,
    pub causality: String,
    pub variability: String,
    pub unit: Option<String>,
    pub start: Option<String>,
    pub description: Option<String>,
}

/// What the host reads of `modelDescription.xml`.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    pub guid: String,
    /// `CoSimulation/@modelIdentifier`: the binary's file name.
    pub model_identifier: String,
    pub variables: Vec<ScalarVariable>,
    /// `DefaultExperiment/@stepSize`, if given.
    pub default_step: Option<f64>,
}

mod xml {
    //! serde shapes of the parts of modelDescription.xml the host reads (attributes are `@name`).
    use serde::Deserialize;

    #[derive(Deserialize)]
    pub struct Root {
        #[serde(rename = "@fmiVersion")]
        pub fmi_version: String,
        #[serde(rename = "@modelName")]
        pub model_name: String,
        #[serde(rename = "@guid", default)]
        pub guid: Option<String>,
        #[serde(rename = "CoSimulation", default)]
        pub co_simulation: Option<CoSimulation>,
        #[serde(rename = "ModelVariables", default)]
        pub model_variables: Option<ModelVariables>,
        #[serde(rename = "DefaultExperiment", default)]
        pub default_experiment: Option<DefaultExperiment>,
    }

    #[derive(Deserialize)]
    pub struct CoSimulation {
        #[serde(rename = "@modelIdentifier")]
        pub model_identifier: String,
    }

    #[derive(Deserialize)]
    pub struct DefaultExperiment {
        #[serde(rename = "@stepSize", default)]
        pub step_size: Option<f64>,
    }

    #[derive(Deserialize, Default)]
    pub struct ModelVariables {
        #[serde(rename = "ScalarVariable", default)]
        pub vars: Vec<ScalarVariable>,
    }

    #[derive(Deserialize, Default)]
    pub struct TypeAttrs {
        #[serde(rename = "@unit", default)]
        pub unit: Option<String>,
        #[serde(rename = "@start", default)]
        pub start: Option<String>,
    }

    #[derive(Deserialize)]
    pub struct ScalarVariable {
        #[serde(rename = "@name")]
        pub name: String,
        #[serde(rename = "@valueReference")]
        pub value_reference: u32,
        #[serde(rename = "@causality", default)]
        pub causality: Option<String>,
        #[serde(rename = "@variability", default)]
        pub variability: Option<String>,
        #[serde(rename = "@description", default)]
        pub description: Option<String>,
        #[serde(rename = "Real", default)]
        pub real: Option<TypeAttrs>,
        #[serde(rename = "Integer", default)]
        pub integer: Option<TypeAttrs>,
        #[serde(rename = "Boolean", default)]
        pub boolean: Option<TypeAttrs>,
        #[serde(rename = "String", default)]
        pub string: Option<TypeAttrs>,
        #[serde(rename = "Enumeration", default)]
        pub enumeration: Option<TypeAttrs>,
    }
}

impl ModelDescription {
    /// Parses `modelDescription.xml` (`path` names the FMU in errors).
    pub fn parse(text: &str, path: &Path) -> Result<Self, HostError> {
        let root: xml::Root =
            quick_xml::de::from_str(text).map_err(|source| HostError::Description {
                path: path.into(),
                source,
            })?;
        let mut variables = Vec::new();
        for v in root.model_variables.unwrap_or_default().vars {
            let (ty, attrs) = match (v.real, v.integer, v.boolean, v.string, v.enumeration) {
                (Some(a), ..) => ("Real", a),
                (_, Some(a), ..) => ("Integer", a),
                (_, _, Some(a), ..) => ("Boolean", a),
                (_, _, _, Some(a), _) => ("String", a),
                (.., Some(a)) => ("Enumeration", a),
                _ => {
                    return Err(HostError::UntypedVariable {
                        path: path.into(),
                        name: v.name,
                        value_reference: v.value_reference,
                    })
                }
            };
            variables.push(ScalarVariable {
                name: v.name,
                value_reference: v.value_reference,
                ty: ty.into(),
                causality: v.causality.unwrap_or_else(|| "local".into()),
                variability: v.variability.unwrap_or_else(|| "continuous".into()),
                unit: attrs.unit,
                start: attrs.start,
                description: v.description,
            });
        }
        Ok(ModelDescription {
            fmi_version: root.fmi_version,
            model_name: root.model_name,
            guid: root.guid.unwrap_or_default(),
            model_identifier: root
                .co_simulation
                .map(|c| c.model_identifier)
                .unwrap_or_default(),
            variables,
            default_step: root.default_experiment.and_then(|d| d.step_size),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn description_parses_types_and_defaults() {
        let xml = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{x}">
  <CoSimulation modelIdentifier="M_id"/>
  <ModelVariables>
    <ScalarVariable name="a" valueReference="3" causality="input"><Real unit="kg" start="1"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0"><Integer/></ScalarVariable>
  </ModelVariables>
  <DefaultExperiment stepSize="0.001"/>
</fmiModelDescription>"#;
        let d = ModelDescription::parse(xml, Path::new("m.fmu")).unwrap();
        assert_eq!(d.model_identifier, "M_id");
        assert_eq!(d.guid, "{x}");
        assert_eq!(d.default_step, Some(1e-3));
        assert_eq!(d.variables[0].ty, "Real");
        assert_eq!(d.variables[0].unit.as_deref(), Some("kg"));
        assert_eq!(d.variables[1].causality, "local");
        assert_eq!(d.variables[1].ty, "Integer");
    }
}
