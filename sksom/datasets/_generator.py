# PLACEHOLDER - to be replaced by the generator helper.
def make_skeleton_actions(*args, **kwargs):
    raise NotImplementedError
