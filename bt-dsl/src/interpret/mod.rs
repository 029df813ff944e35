//! The interpreter: runs a checked program directly, with the semantics of the language
//! reference, independently of the code generator.
