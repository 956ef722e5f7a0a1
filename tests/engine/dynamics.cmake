# tests of engine/dynamics
