% Octave 7 shim: contains() for a char row and a char pattern (MFeval's readTIR asks it for CR)
function tf = contains(str, pattern)
tf = ~isempty(strfind(str, pattern));
end
