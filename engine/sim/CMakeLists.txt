# sources of engine/sim
