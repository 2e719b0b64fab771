//! File output and input: linear OpenEXR written atomically with the attributes that record how an image was
//! made, and the EXR reader the tonemapping and comparison stages use.

pub mod atomic_file;
pub mod exr_read;
pub mod exr_write;
pub mod exr_zip;
pub mod json_text;
