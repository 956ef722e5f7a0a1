# tests of engine/mesh
