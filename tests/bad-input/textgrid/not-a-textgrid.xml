<PHONEME time="0.5" textgrid="not-a-textgrid.TextGrid"/>
