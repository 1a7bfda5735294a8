//! Mesh coding: input preparation, Face Fixer, texture mapping, quantization, prediction.
