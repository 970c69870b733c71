"""Drivers for the external programs that compile, cross-compile and run shaders: glslang,
spirv-opt, spirv-cross, a headless OpenGL context through EGL, and g++."""
