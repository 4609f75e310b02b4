fn main() {
    fmi2_description::build_script(std::path::Path::new(
        "../../modelDescription/QuadrotorPlant.xml",
    ));
    // Link libgcc statically so the FMU needs nothing beyond libc and libm (checklist item 4).
    println!("cargo:rustc-cdylib-link-arg=-static-libgcc");
}
