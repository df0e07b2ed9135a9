// First piece of every test stage: the C++ side injects its #define block after #version.
#version 330 core
