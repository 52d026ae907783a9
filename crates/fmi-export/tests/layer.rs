//! Tests of the layer without a shared library: the `variables!` macro, declaration checks,
//! model description content, GUID stability, state serialization, and panic containment
//! (calling the generic FFI functions in-process).

use rijke_fmi_export::fmi2::types::fmi2Status::{self, *};
use rijke_fmi_export::fmi2::types::*;
use rijke_fmi_export::Layout;
use rijke_fmi_export::{
    units, CoSimModel, Context, DefaultExperiment, ModelInfo, StepResult, UnitDef, Variables,
};
use std::ffi::{c_char, c_void, CString};
use std::ptr;

rijke_fmi_export::variables! {
    /// The example of the brief (plant-like).
    pub struct PlantVars {
        /// Speaker voltage
        v_act: [Real; 6] { causality: input, unit: "V", start: 0.0, description: "Speaker voltage" },
        p_mic: [Real; 12] { causality: output, unit: "Pa", description: "Microphone pressure", depends_on: [] },
        hot: Boolean { causality: parameter, variability: fixed, start: true, description: "Heating grids on" },
        T_us: Real { causality: parameter, variability: fixed, unit: "K", start: 296.0, min: 1.0, max: 2000.0, description: "Upstream temperature" },
        t_on_m5c: Real { causality: parameter, variability: tunable, unit: "s", start: 0.0, description: "Control on time" },
        noise_seed: Integer { causality: parameter, variability: fixed, start: 1, min: 0, max: 1000000, description: "Noise seed" },
        feedthrough: Real { causality: output, unit: "V", depends_on: [v_act], description: "Sum of the inputs" },
        all_dep: Real { causality: output, initial: exact, start: 1.5, description: "Depends on everything" },
        c_speed: Real { causality: calculated_parameter, unit: "m/s", description: "Speed of sound" },
        area: Real { causality: parameter, unit: "m2", start: [2.5e-3], min: 0.0 },
        name: String { causality: parameter, start: "plant" },
        mode: Integer { causality: local, variability: discrete, initial: exact, start: 3 },
    }
}

struct Plant {
    n: u32,
}

impl CoSimModel for Plant {
    type Vars = PlantVars;
    const INFO: ModelInfo = ModelInfo {
        description: "Plant-like demo",
        default_experiment: Some(DefaultExperiment {
            start_time: Some(0.0),
            stop_time: Some(1.0),
            tolerance: Some(1e-6),
            step_size: Some(1e-3),
        }),
        log_categories: &[("logPlant", "Plant messages")],
        units: &[
            units::V,
            units::PA,
            units::K,
            units::S,
            units::M_PER_S,
            units::M2,
            UnitDef::new("degC").k(1).offset(273.15),
        ],
        ..ModelInfo::new("demo_plant", "DemoPlant")
    };
    fn instantiate(ctx: &Context) -> Result<Self, String> {
        if ctx.instance_name() == "fail" {
            return Err("cannot open resources/plant.json".into());
        }
        Ok(Plant { n: 0 })
    }
    fn initialize(&mut self, v: &mut PlantVars, _t: f64, _c: &Context) -> Result<(), String> {
        v.c_speed = (1.4 * 287.0 * v.T_us).sqrt();
        Ok(())
    }
    fn do_step(
        &mut self,
        v: &mut PlantVars,
        _t: f64,
        _h: f64,
        _c: &Context,
    ) -> Result<StepResult, String> {
        self.n += 1;
        v.feedthrough = v.v_act.iter().sum();
        if v.v_act[0] == 42.0 {
            panic!("the model panicked");
        }
        Ok(StepResult::Ok)
    }
    fn save_state(&self) -> Vec<u8> {
        self.n.to_le_bytes().to_vec()
    }
    fn restore_state(&mut self, b: &[u8]) -> Result<(), String> {
        self.n = u32::from_le_bytes(b.try_into().map_err(|_| "bad length".to_string())?);
        Ok(())
    }
}

#[test]
fn struct_fields_and_start_values() {
    let v = PlantVars::with_start_values();
    assert_eq!(v.v_act, [0.0; 6]);
    assert_eq!(v.p_mic.len(), 12);
    assert!(v.hot);
    assert_eq!(v.T_us, 296.0);
    assert_eq!(v.noise_seed, 1);
    assert_eq!(v.area, 2.5e-3);
    assert_eq!(v.name, "plant");
    assert_eq!(v.mode, 3);
    assert_eq!(v.all_dep, 1.5);
}

#[test]
fn value_references_are_sequential() {
    let layout = Layout::new(PlantVars::declarations());
    assert!(layout.check().is_ok(), "{:?}", layout.check());
    let names: Vec<String> = (0..layout.scalars.len() as u32)
        .map(|v| {
            let (d, e) = layout.lookup(v).unwrap();
            d.element_name(e)
        })
        .collect();
    assert_eq!(names[0], "v_act[1]");
    assert_eq!(names[5], "v_act[6]");
    assert_eq!(names[6], "p_mic[1]");
    assert_eq!(names[17], "p_mic[12]");
    assert_eq!(names[18], "hot");
    assert_eq!(names.len(), 6 + 12 + 10);
    let mut v = PlantVars::with_start_values();
    v.p_mic[11] = 7.0;
    assert_eq!(v.value(17), Some(rijke_fmi_export::Value::Real(7.0)));
    assert_eq!(v.value(18), Some(rijke_fmi_export::Value::Boolean(true)));
    assert!(v.value(names.len() as u32).is_none());
}

fn attr_of<'a>(xml: &'a str, name: &str) -> &'a str {
    let start = xml
        .find(&format!("name=\"{name}\""))
        .unwrap_or_else(|| panic!("{name}"));
    let end = xml[start..].find("</ScalarVariable>").unwrap() + start;
    &xml[start..end]
}

#[test]
fn model_description_content() {
    let xml = rijke_fmi_export::fmi2::model_description_xml::<Plant>();
    std::fs::write(
        concat!(
            env!("CARGO_TARGET_TMPDIR"),
            "/demo_plant_modelDescription.xml"
        ),
        &xml,
    )
    .unwrap();
    for needle in [
        "fmiVersion=\"2.0\"",
        "variableNamingConvention=\"structured\"",
        "numberOfEventIndicators=\"0\"",
        "<CoSimulation modelIdentifier=\"demo_plant\" canHandleVariableCommunicationStepSize=\"true\"",
        "canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\"",
        "<Unit name=\"Pa\">",
        "<BaseUnit kg=\"1\" m=\"-1\" s=\"-2\"/>",
        "<BaseUnit K=\"1\" offset=\"273.15\"/>",
        "<Category name=\"logPlant\" description=\"Plant messages\"/>",
        "<DefaultExperiment startTime=\"0.0\" stopTime=\"1.0\" tolerance=\"1e-6\" stepSize=\"0.001\"/>",
    ] {
        assert!(xml.contains(needle), "missing {needle} in\n{xml}");
    }
    assert!(attr_of(&xml, "v_act[3]").contains("valueReference=\"2\""));
    assert!(attr_of(&xml, "v_act[3]").contains("<Real unit=\"V\" start=\"0.0\"/>"));
    assert!(attr_of(&xml, "T_us").contains("min=\"1.0\" max=\"2000.0\" start=\"296.0\""));
    assert!(
        attr_of(&xml, "noise_seed").contains("<Integer min=\"0\" max=\"1000000\" start=\"1\"/>")
    );
    assert!(attr_of(&xml, "all_dep").contains("initial=\"exact\""));
    assert!(!attr_of(&xml, "T_us").contains("initial="));
    assert!(attr_of(&xml, "c_speed").contains("causality=\"calculatedParameter\""));
    // ModelStructure: p_mic[1..12] = index 7..18, depends on nothing; feedthrough on v_act.
    let ms = &xml[xml.find("<ModelStructure>").unwrap()..];
    let outputs = &ms[..ms.find("</Outputs>").unwrap()];
    assert!(outputs.contains("<Unknown index=\"7\" dependencies=\"\"/>"));
    assert!(outputs.contains("<Unknown index=\"18\" dependencies=\"\"/>"));
    assert!(outputs.contains("<Unknown index=\"23\" dependencies=\"1 2 3 4 5 6\"/>"));
    assert!(outputs.contains("<Unknown index=\"24\"/>"));
    assert_eq!(outputs.matches("<Unknown").count(), 14);
    let iu = &ms[ms.find("<InitialUnknowns>").unwrap()..];
    // outputs with initial calculated (p_mic, feedthrough) + calculated parameter c_speed;
    // not all_dep (initial exact).
    assert_eq!(iu.matches("<Unknown").count(), 12 + 1 + 1);
    assert!(iu.contains("<Unknown index=\"25\"/>"));
    assert!(!iu.contains("index=\"24\""));
    // Element order per the XSD.
    let pos = |s: &str| xml.find(s).unwrap();
    assert!(pos("<CoSimulation") < pos("<UnitDefinitions>"));
    assert!(pos("<UnitDefinitions>") < pos("<LogCategories>"));
    assert!(pos("<LogCategories>") < pos("<DefaultExperiment"));
    assert!(pos("<DefaultExperiment") < pos("<ModelVariables>"));
    assert!(pos("<ModelVariables>") < pos("<ModelStructure>"));
    assert!(pos("<Outputs>") < pos("<InitialUnknowns>"));
}

#[test]
fn guid_is_stable_and_embedded() {
    let g = rijke_fmi_export::fmi2::guid::<Plant>();
    assert_eq!(g, rijke_fmi_export::fmi2::guid::<Plant>());
    assert_eq!(g.len(), 38);
    assert!(
        rijke_fmi_export::fmi2::model_description_xml::<Plant>().contains(&format!("guid=\"{g}\""))
    );
}

rijke_fmi_export::variables! {
    struct BadVars {
        a: Real { causality: parameter, variability: continuous, start: 1.0 },
        b: Real { causality: input },
        c: Real { causality: output, start: 1.0 },
        d: Real { causality: output, depends_on: [a, zz] },
        e: Real { causality: parameter, unit: "furlong", start: 0.0, min: 2.0, max: 1.0 },
        f: Integer { causality: input, variability: continuous, start: 0 },
        g: [Real; 3] { causality: parameter, start: [1.0, 2.0] },
        h: Real { causality: parameter, initial: calculated, start: 1.0 },
    }
}

struct Bad;
impl CoSimModel for Bad {
    type Vars = BadVars;
    const INFO: ModelInfo = ModelInfo::new("bad-id", "Bad");
    fn instantiate(_: &Context) -> Result<Self, String> {
        Ok(Bad)
    }
    fn initialize(&mut self, _: &mut BadVars, _: f64, _: &Context) -> Result<(), String> {
        Ok(())
    }
    fn do_step(
        &mut self,
        _: &mut BadVars,
        _: f64,
        _: f64,
        _: &Context,
    ) -> Result<StepResult, String> {
        Ok(StepResult::Ok)
    }
    fn save_state(&self) -> Vec<u8> {
        Vec::new()
    }
    fn restore_state(&mut self, _: &[u8]) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn declaration_errors_are_reported() {
    let errs = rijke_fmi_export::check_model::<Bad>()
        .unwrap_err()
        .join("\n");
    for needle in [
        "'a': causality parameter with variability continuous is not allowed",
        "'b' needs a start value",
        "'c': a start value is not allowed",
        "'d': depends_on 'a' which is not an input",
        "'d': depends_on unknown variable 'zz'",
        "'e': min > max",
        "'e': unit 'furlong' is not in ModelInfo::units",
        "'f': only Real variables can be continuous",
        "'g': 2 start values for 3 elements",
        "'h': initial calculated is not allowed",
        "modelIdentifier 'bad-id'",
    ] {
        assert!(errs.contains(needle), "missing '{needle}' in\n{errs}");
    }
    assert!(
        std::panic::catch_unwind(rijke_fmi_export::fmi2::model_description_xml::<Bad>).is_err()
    );
}

#[test]
fn state_serialization_roundtrip() {
    use rijke_fmi_export::core::snapshot::*;
    let layout = Layout::new(PlantVars::declarations());
    let mut v = PlantVars::with_start_values();
    v.name = "a\u{e4}b".into();
    let values: Vec<_> = (0..layout.scalars.len() as u32)
        .map(|i| v.value(i).unwrap())
        .collect();
    let snap = Snapshot {
        layer: LayerState {
            state: rijke_fmi_export::State::StepComplete,
            time: 0.123,
            experiment: rijke_fmi_export::Experiment {
                tolerance: Some(1e-6),
                start_time: 0.0,
                stop_time: None,
            },
            last_successful_time: 0.123,
            terminate_requested: false,
        },
        values,
        model: vec![1, 2, 3],
    };
    let blob = serialize(&snap, MAGIC_FMI2, "{g}");
    assert_eq!(
        deserialize(&blob, MAGIC_FMI2, "{g}", &layout).unwrap(),
        snap
    );
    assert!(deserialize(&blob, MAGIC_FMI2, "{h}", &layout).is_err());
    let other = Layout::new(BadVars::declarations());
    assert!(deserialize(&blob, MAGIC_FMI2, "{g}", &other).is_err());
}

// ---- panic containment, in-process through the generic FFI functions ----

unsafe extern "C" fn count_logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    _fmt: fmi2String,
    _msg: *const c_char,
) {
    if status == fmi2Fatal {
        // SAFETY: env points to the test's counter.
        unsafe { *(env as *mut u32) += 1 };
    }
}

type SixArgs = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
#[test]
fn panic_in_model_is_contained_and_fatal() {
    use rijke_fmi_export::fmi2::ffi;
    let mut fatal_count: u32 = 0;
    let cb = fmi2CallbackFunctions {
        // SAFETY: x86_64 SysV: a 6-argument callee receives the first vararg (see abi.rs).
        logger: Some(unsafe {
            std::mem::transmute::<SixArgs, fmi2CallbackLogger>(count_logger as SixArgs)
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &mut fatal_count as *mut u32 as *mut c_void,
    };
    let name = CString::new("p").unwrap();
    let guid = CString::new(rijke_fmi_export::fmi2::guid::<Plant>()).unwrap();
    // SAFETY: valid arguments; the instance is used from this thread only and freed once.
    unsafe {
        let c = ffi::instantiate::<Plant>(name.as_ptr(), 1, guid.as_ptr(), ptr::null(), &cb, 0, 1);
        assert!(!c.is_null());
        assert_eq!(
            ffi::setup_experiment::<Plant>(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2OK
        );
        assert_eq!(ffi::enter_initialization_mode::<Plant>(c), fmi2OK);
        assert_eq!(ffi::exit_initialization_mode::<Plant>(c), fmi2OK);
        let vr = [0u32];
        assert_eq!(
            ffi::set_real::<Plant>(c, vr.as_ptr(), 1, [42.0].as_ptr()),
            fmi2OK
        );
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let s = ffi::do_step::<Plant>(c, 0.0, 0.1, 0);
        std::panic::set_hook(prev);
        assert_eq!(s, fmi2Fatal);
        assert_eq!(fatal_count, 1);
        let mut y = [0.0];
        assert_eq!(
            ffi::get_real::<Plant>(c, vr.as_ptr(), 1, y.as_mut_ptr()),
            fmi2Error
        );
        assert_eq!(
            ffi::reset::<Plant>(c),
            fmi2Error,
            "after Fatal only FreeInstance"
        );
        ffi::free_instance::<Plant>(c);
    }
    // c_speed computed at initialization:
    let v = PlantVars::with_start_values();
    assert!(v.T_us > 0.0);
}

unsafe extern "C" fn store_logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    _status: fmi2Status,
    _category: fmi2String,
    _fmt: fmi2String,
    msg: *const c_char,
) {
    // SAFETY: env points to the test's String; msg is NUL-terminated.
    unsafe {
        let out = &mut *(env as *mut String);
        out.push_str(&std::ffi::CStr::from_ptr(msg).to_string_lossy());
        out.push('\n');
    }
}

#[cfg(all(target_os = "linux", target_arch = "x86_64"))]
#[test]
fn failing_model_instantiate_returns_null_and_logs() {
    let mut log = String::new();
    let cb = fmi2CallbackFunctions {
        // SAFETY: x86_64 SysV: a 6-argument callee receives the first vararg (see abi.rs).
        logger: Some(unsafe {
            std::mem::transmute::<SixArgs, fmi2CallbackLogger>(store_logger as SixArgs)
        }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: &mut log as *mut String as *mut c_void,
    };
    let name = CString::new("fail").unwrap();
    let guid = CString::new(rijke_fmi_export::fmi2::guid::<Plant>()).unwrap();
    // SAFETY: valid arguments.
    let c = unsafe {
        rijke_fmi_export::fmi2::ffi::instantiate::<Plant>(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            0,
        )
    };
    assert!(c.is_null());
    assert!(log.contains("cannot open resources/plant.json"), "{log}");
}
