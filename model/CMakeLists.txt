# ms_model: the latent stylizer networks (LibTorch, linked PRIVATE). Built from issue 4 on.
