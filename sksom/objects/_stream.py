"""Frame-by-frame use of a fitted ActorObjectClassifier."""

import numpy as np
from sklearn.utils.validation import check_is_fitted

__all__ = ["ActorObjectStream"]


class ActorObjectStream:
    """Feed a fitted :class:`ActorObjectClassifier` one frame at a time.

    Each :meth:`update` appends a skeleton frame and the objects' positions
    in it, and returns the decision on the scene so far (the classifier's
    ``predict`` on all frames received since the last :meth:`reset`). The
    work of an update grows with the frames received: this is for scenes of
    the length of one action, as in the paper's online recognition, not for
    unbounded streams (see :class:`~sksom.online.OnlineActionRecognizer`).

    Parameters
    ----------
    classifier : ActorObjectClassifier
        A fitted classifier.
    min_frames : int, default=3
        Frames needed before the first decision; until then :meth:`update`
        returns None.

    Examples
    --------
    >>> from sksom.datasets import make_object_actions
    >>> from sksom.objects import ActorObjectClassifier, ActorObjectStream
    >>> from sksom.pipelines import make_svm_baseline
    >>> X, Y = make_object_actions(n_subjects=2, n_repetitions=2, random_state=0,
    ...                            return_X_y=True)
    >>> clf = ActorObjectClassifier(make_svm_baseline(), object_n_rows=4, object_n_columns=4,
    ...                             random_state=0).fit(X, Y)
    >>> stream = ActorObjectStream(clf)
    >>> skeleton, objects = X[0]
    >>> decisions = [stream.update(s, o) for s, o in zip(skeleton, objects)]
    >>> decisions[0] is None, bool((decisions[-1] == clf.predict([X[0]])[0]).all())
    (True, True)
    """

    def __init__(self, classifier, *, min_frames=3):
        check_is_fitted(classifier)
        if min_frames < 1:
            raise ValueError(f"min_frames must be at least 1, got {min_frames}.")
        self.classifier = classifier
        self.min_frames = min_frames
        self.reset()

    def reset(self):
        """Forget the frames received: the next update starts a new scene."""
        self._skeleton, self._objects = [], []
        return self

    @property
    def n_frames_(self):
        """Frames received since the last reset."""
        return len(self._skeleton)

    def update(self, skeleton_frame, objects_frame):
        """Add one frame and classify the scene so far.

        Parameters
        ----------
        skeleton_frame : array-like of shape (n_joints, 3)
        objects_frame : array-like of shape (K, 3)
            The objects' positions in this frame (NaN for an object not
            seen); ``K`` stays the same within a scene.

        Returns
        -------
        decision : ndarray of shape (2,) or None
            Action and object index, or None before ``min_frames`` frames.
        """
        objects_frame = np.asarray(objects_frame, dtype=np.float64)
        if self._objects and objects_frame.shape != self._objects[0].shape:
            raise ValueError(
                f"Frame {self.n_frames_} has objects of shape {objects_frame.shape}, but the "
                f"scene started with {self._objects[0].shape}; call reset() for a new scene."
            )
        self._skeleton.append(np.asarray(skeleton_frame))
        self._objects.append(objects_frame)
        if self.n_frames_ < self.min_frames:
            return None
        scene = (np.stack(self._skeleton), np.stack(self._objects))
        return self.classifier.predict([scene])[0]
