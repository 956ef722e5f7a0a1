# tests of engine/sim
