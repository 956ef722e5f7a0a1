# tests of engine/geometry
