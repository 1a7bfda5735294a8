//! Interpolator coding: key-scale recovery, predicted keys, quantized positions and rotations.
