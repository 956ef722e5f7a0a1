# sources of engine/model
