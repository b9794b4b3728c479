# env: owned by its issue
