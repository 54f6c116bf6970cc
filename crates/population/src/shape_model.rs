//! placeholder: the shape model (helper)
