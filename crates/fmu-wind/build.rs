fn main() {
    fmi2_description::build_script(std::path::Path::new(
        "../../modelDescription/WindDisturbance.xml",
    ));
}
