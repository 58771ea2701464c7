//! The PLCopen XML export (`delta generate --lang st --plcopen`): a
//! well-formed TC6 XML 2.01 project with one data type per ST `TYPE`, one
//! function POU per ST `FUNCTION` and the status constants; and the same
//! program, shown by rebuilding the Structured Text from the XML alone and
//! running every model's self-test on it with the test interpreter.

use crate::common::cli::delta;
use crate::common::st::{Program, Value};
use delta_codegen::emit::st::StBackend;
use delta_codegen::emit::{plcopen_project, Backend, File, Float, ModelProgram};
use delta_codegen::Builder;
use delta_codegen::Model;
use roxmltree::{Document, Node};
use std::sync::OnceLock;

const TC6: &str = "http://www.plcopen.org/xml/tc6_0201";

/// The ST files and their PLCopen export, from programs derived once.
fn export(float: Float) -> (Vec<File>, File) {
    static PROGRAMS: OnceLock<Vec<ModelProgram>> = OnceLock::new();
    let programs = PROGRAMS.get_or_init(|| Builder::all().programs().unwrap());
    let files = StBackend { float }.files(programs).unwrap();
    let xml = plcopen_project(&files, "delta_dynamics").unwrap();
    assert_eq!(xml.path, "delta_dynamics.xml");
    (files, xml)
}

#[test]
fn the_builder_writes_the_export_after_the_structured_text() {
    let (_, files) = Builder::new(Model::Simplified).plcopen(true).st_files().unwrap();
    let names: Vec<&str> = files.iter().map(|f| f.path.as_str()).collect();
    assert_eq!(names, ["delta_common.st", "delta_s.st", "delta_dynamics.xml"]);
    assert_eq!(files[2], plcopen_project(&files[..2], "delta_dynamics").unwrap());
}

fn children<'a>(n: Node<'a, 'a>, name: &'a str) -> impl Iterator<Item = Node<'a, 'a>> {
    n.children().filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn child<'a>(n: Node<'a, 'a>, name: &str) -> Node<'a, 'a> {
    n.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
        .unwrap_or_else(|| panic!("<{}> has no <{name}>", n.tag_name().name()))
}

/// The ST spelling of a `<type>` (or `<baseType>`, `<returnType>`) element.
fn st_type(t: Node) -> String {
    let e = t.children().find(|c| c.is_element()).expect("a type element");
    match e.tag_name().name() {
        "array" => {
            let d = child(e, "dimension");
            format!(
                "ARRAY[{}..{}] OF {}",
                d.attribute("lower").unwrap(),
                d.attribute("upper").unwrap(),
                st_type(child(e, "baseType"))
            )
        }
        "derived" => e.attribute("name").unwrap().to_string(),
        elementary => elementary.to_string(),
    }
}

fn text_of(n: Node) -> String {
    let x = child(n, "xhtml");
    assert_eq!(x.tag_name().namespace(), Some("http://www.w3.org/1999/xhtml"));
    x.text().unwrap_or("").to_string()
}

/// The Structured Text the XML describes, declaration by declaration.
fn structured_text(doc: &Document) -> String {
    let root = doc.root_element();
    let mut st = String::new();
    let types = child(root, "types");
    for t in children(child(types, "dataTypes"), "dataType") {
        let name = t.attribute("name").unwrap();
        let base = child(t, "baseType");
        if base.children().any(|c| c.is_element() && c.tag_name().name() == "array") {
            st += &format!("TYPE {name} : {};\nEND_TYPE\n", st_type(base));
            continue;
        }
        st += &format!("TYPE {name} :\nSTRUCT\n");
        for v in children(child(base, "struct"), "variable") {
            st += &format!("    {} : {};\n", v.attribute("name").unwrap(), st_type(child(v, "type")));
        }
        st += "END_STRUCT;\nEND_TYPE\n";
    }
    let config = child(child(child(root, "instances"), "configurations"), "configuration");
    let globals = child(config, "globalVars");
    assert_eq!(globals.attribute("constant"), Some("true"));
    st += "VAR_GLOBAL CONSTANT\n";
    for v in children(globals, "variable") {
        let value = child(child(v, "initialValue"), "simpleValue").attribute("value").unwrap();
        st += &format!("    {} : {} := {value};\n", v.attribute("name").unwrap(), st_type(child(v, "type")));
    }
    st += "END_VAR\n";
    for pou in children(child(types, "pous"), "pou") {
        assert_eq!(pou.attribute("pouType"), Some("function"));
        let interface = child(pou, "interface");
        st += &format!("FUNCTION {} : {}\n", pou.attribute("name").unwrap(), st_type(child(interface, "returnType")));
        for block in interface.children().filter(|c| c.is_element() && c.tag_name().name() != "returnType") {
            let kind = match block.tag_name().name() {
                "inputVars" => "VAR_INPUT",
                "inOutVars" => "VAR_IN_OUT",
                "outputVars" => "VAR_OUTPUT",
                "localVars" => "VAR",
                other => panic!("an unexpected variable list {other}"),
            };
            st += kind;
            st += "\n";
            for v in children(block, "variable") {
                st += &format!("    {} : {};\n", v.attribute("name").unwrap(), st_type(child(v, "type")));
            }
            st += "END_VAR\n";
        }
        st += &text_of(child(child(pou, "body"), "ST"));
        st += "END_FUNCTION\n";
    }
    st
}

#[test]
fn the_export_is_a_tc6_project_with_every_declaration_of_the_structured_text() {
    let (files, xml) = export(Float::F64);
    let doc = Document::parse(&xml.text).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!((root.tag_name().name(), root.tag_name().namespace()), ("project", Some(TC6)));
    for (element, required) in
        [("fileHeader", &["companyName", "productName", "productVersion", "creationDateTime"][..])]
    {
        let e = child(root, element);
        for a in required {
            assert!(e.attribute(*a).is_some(), "{element} needs {a}");
        }
    }
    assert_eq!(child(root, "contentHeader").attribute("name"), Some("delta_dynamics"));
    // The names the ST declares, and the XML's.
    let declared = |kw: &str| -> Vec<String> {
        files
            .iter()
            .flat_map(|f| f.text.lines())
            .filter_map(|l| l.strip_prefix(kw))
            .map(|rest| rest.split(' ').next().unwrap().to_string())
            .collect()
    };
    let types = child(root, "types");
    let names = |list: &str, item: &str| -> Vec<String> {
        children(child(types, list), item).map(|n| n.attribute("name").unwrap().to_string()).collect()
    };
    assert_eq!(names("dataTypes", "dataType"), declared("TYPE "));
    let functions = declared("FUNCTION ");
    assert_eq!(names("pous", "pou"), functions);
    for m in ["s", "f", "fp"] {
        for entry in
            ["prepare", "tau_mixed", "tau_joint_ext", "tau_cartesian", "forward_joint", "regressor_mixed", "selftest"]
        {
            assert!(functions.contains(&format!("delta_{m}_{entry}")), "delta_{m}_{entry}");
        }
    }
    let statuses: Vec<&str> = children(
        child(child(child(child(root, "instances"), "configurations"), "configuration"), "globalVars"),
        "variable",
    )
    .map(|v| v.attribute("name").unwrap())
    .collect();
    assert_eq!(statuses, ["DELTA_OK", "DELTA_EINVAL", "DELTA_ESINGULAR", "DELTA_EUNREACHABLE", "DELTA_EINCONSISTENT"]);
}

#[test]
fn the_structured_text_rebuilt_from_the_export_passes_every_self_test() {
    for float in [Float::F64, Float::F32] {
        let (_, xml) = export(float);
        let doc = Document::parse(&xml.text).unwrap();
        let st = structured_text(&doc);
        let prog = Program::parse(&[&st]).unwrap_or_else(|e| panic!("{float:?}: {e}"));
        for model in Model::ALL {
            let (n, _) = prog.call(&format!("delta_{}_selftest", model.short_name()), vec![]).unwrap();
            assert_eq!(n, Value::Real(0.0), "{float:?} {model}");
        }
    }
}

#[test]
fn the_export_is_deterministic_and_only_for_structured_text() {
    assert_eq!(export(Float::F64).1, export(Float::F64).1);
    let o = delta(&["generate", "--lang", "c", "--plcopen", "--out", "unused"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--plcopen applies to Structured Text"));
}
