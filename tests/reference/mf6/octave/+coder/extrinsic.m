% Octave shim: MATLAB Coder's coder.extrinsic (MFeval calls it for code generation) does nothing here
function extrinsic(varargin)
end
