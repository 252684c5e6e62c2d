# PLACEHOLDER - to be replaced by the loader helper.
def read_skeleton_file(*args, **kwargs):
    raise NotImplementedError
