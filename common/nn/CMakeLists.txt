# nn: owned by its issue
