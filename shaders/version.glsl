#version 400 core
